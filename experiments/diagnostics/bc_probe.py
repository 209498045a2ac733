"""How well the DQN's network can imitate A* at all, from which inputs: behaviour cloning.

    python experiments/diagnostics/bc_probe.py collect --maps maps/val --episodes 6 --seed 5000 --out val.npz
                                           [--astar FIELD=VALUE,...]
    python experiments/diagnostics/bc_probe.py fit TRAIN.npz --test val.npz [--steps 6000] [--shift 0 3]
                                       [--inputs local local+wide] [--json OUT.json]

``collect`` drives A* episodes (maps/train or maps/val) in the env of ``configs/main.yaml`` and
saves, at every state, the DQN's observation (``local``: the 8 m heading-up crops of occupancy and
heat, or whichever channels the preset's ``env.observation`` names), a ``wide`` view of the
occupancy and heat belief grids (32 m heading-up, 0.5 m cells: the whole building), the vector
inputs (the velocity, by default) and A*'s action.

``fit`` trains the Q-network (``fireugv.agent.networks.QNetwork``) as a classifier of A*'s action
(cross-entropy, Adam 1e-4, batch 32) and reports its accuracy on the training states, on held-out
ones and on ``--test``. ``TRAIN.npz`` is a ``collect`` file, or a run's checkpointed replay
(``checkpoints/replay_*.npz``, its demonstration transitions; the newest 80 % in each env stream's
write order train, the oldest 20 % are held out; ``local`` inputs only). One network per
``--shift`` (random shifts of up to that many cells as augmentation, edge-padded, as DrQ does for
pixels; 0 = none) and per ``--inputs``. Accuracy on fresh states is the most an observation-only
imitation of this A* gets from these data; part of what it misses is A*'s own memory (its plan, its
stuck counter), which no single observation shows.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import cv2
import numpy as np
import torch
import torch.nn.functional as F

from fireugv.agent.demo import expert_steps
from fireugv.agent.dqn import obs_to_arrays
from fireugv.agent.heuristic import make_heuristic, parse_fields
from fireugv.agent.networks import QNetwork
from fireugv.config import HeuristicConfig
from fireugv.env import FireUGVEnv
from fireugv.grid import GridSpec
from fireugv.observation import UNKNOWN, ObservationBuilder
from fireugv.train import load_run_config
from fireugv.types import Action, Belief

sys.path[:0] = [
    str(Path(__file__).resolve().parent),
    str(Path(__file__).resolve().parents[1]),
]  # demos, lab
from demos import saved_demonstrations  # noqa: E402
from lab import held_out  # noqa: E402

WIDE_CELL = 0.5  # [m]: 64 cells x 0.5 m = a 32 m window, the largest building's 26 m and more


class WideView:
    """The belief grids block-averaged to ``WIDE_CELL`` and cut heading-up like the observation."""

    def __init__(self, obs_cfg):
        self.builder = ObservationBuilder(
            dataclasses.replace(obs_cfg, cell=WIDE_CELL, border_heat=False)
        )

    def __call__(self, b: Belief) -> np.ndarray:
        s = b.spec
        k = max(1, round(WIDE_CELL / s.resolution))
        h, w = s.height // k, s.width // k
        spec = GridSpec(s.origin_x, s.origin_y, s.resolution * k, w, h)
        out = []
        for grid, outside in ((b.occupancy, UNKNOWN), (b.heat, 0)):
            coarse = cv2.resize(grid[: h * k, : w * k], (w, h), interpolation=cv2.INTER_AREA)
            out.append(self.builder.crop(coarse, spec, b.pose, outside))
        return np.stack(out)


def collect(maps: str, episodes: int, seed: int, astar_cfg: HeuristicConfig, config: str) -> dict:
    env_cfg = load_run_config(config).env
    env, wide = FireUGVEnv(maps, env_cfg), WideView(env_cfg.observation)
    rows = {"local": [], "wide": [], "vector": [], "action": []}
    for obs, b, a in expert_steps(env, make_heuristic(astar_cfg), range(seed, seed + episodes)):
        g, v = obs_to_arrays(obs, env_cfg.observation)
        for key, x in (("local", g[0]), ("wide", wide(b)), ("vector", v[0]), ("action", a)):
            rows[key].append(x)
    env.close()
    return {k: np.array(x, dtype=np.int64 if k == "action" else None) for k, x in rows.items()}


def replay_split(path: str, held: float = 0.2) -> tuple[dict, dict]:
    """(train, held-out) states of a saved replay's demonstration transitions: the newest
    ``1 - held`` and the oldest ``held`` of each env stream."""
    parts = ([], [])
    for stream in saved_demonstrations(path):
        k = int(round(len(stream["action"]) * held))
        parts[0].append({n: x[k:] for n, x in stream.items()})
        parts[1].append({n: x[:k] for n, x in stream.items()})
    train, test = ({"local" if n == "grid" else n: np.concatenate([p[n] for p in part])
                    for n in ("grid", "vector", "action")} for part in parts)  # fmt: skip
    if not len(train["action"]) or not len(test["action"]):
        n = len(train["action"]) + len(test["action"])
        raise SystemExit(f"{path}: too few demonstration transitions to split ({n})")
    return train, test


def states(path: str) -> dict:
    """A ``collect`` file's arrays (one written before the vector inputs were configurable holds
    ``velocity`` where ``vector`` is)."""
    with np.load(path) as z:
        d = dict(z)
    if "velocity" in d:
        d["vector"] = d.pop("velocity")
    return d


def episode_split(d: dict, held: float = 0.2) -> tuple[dict, dict]:
    """(train, held-out) of a ``collect`` file: its last ``held`` of states (other episodes)."""
    k = len(d["action"]) - int(round(len(d["action"]) * held))
    return {n: x[:k] for n, x in d.items()}, {n: x[k:] for n, x in d.items()}


def shift(grid: np.ndarray, pad: int, rng: np.random.Generator) -> np.ndarray:
    """Each of ``grid`` [N, C, H, W] moved by its own random offset of up to ``pad`` cells
    (edge-padded, then cropped back to H x W)."""
    if pad == 0:
        return grid
    n, _, h, w = grid.shape
    padded = np.pad(grid, ((0, 0), (0, 0), (pad, pad), (pad, pad)), mode="edge")
    dy, dx = rng.integers(0, 2 * pad + 1, (2, n))
    return np.stack([padded[i, :, dy[i] : dy[i] + h, dx[i] : dx[i] + w] for i in range(n)])


def inputs(d: dict, which: str) -> np.ndarray:
    if which == "local":
        return d["local"]
    if "wide" not in d:
        raise SystemExit(f"--inputs {which}: these states have no wide view (a replay has none)")
    return d["wide"] if which == "wide" else np.concatenate([d["local"], d["wide"]], axis=1)


def accuracy(net: QNetwork, x: np.ndarray, d: dict, chunk: int = 512) -> float:
    with torch.no_grad():
        q = [net(torch.from_numpy(x[i : i + chunk]), torch.from_numpy(d["vector"][i : i + chunk]))
             for i in range(0, len(x), chunk)]  # fmt: skip
    return round(float((torch.cat(q).argmax(1).numpy() == d["action"]).mean()), 3)


def clone(x: np.ndarray, d: dict, steps: int, pad: int, seed: int) -> QNetwork:
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    net = QNetwork(len(Action), x.shape[-1], channels=x.shape[1], vector=d["vector"].shape[1])
    opt = torch.optim.Adam(net.parameters(), lr=1e-4)
    for _ in range(steps):
        i = rng.integers(0, len(x), 32)
        logits = net(torch.from_numpy(shift(x[i], pad, rng)), torch.from_numpy(d["vector"][i]))
        loss = F.cross_entropy(logits, torch.from_numpy(d["action"][i]))
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    return net


def fit(args) -> dict:
    torch.set_num_threads(1)
    with np.load(args.train) as src:
        is_replay = "demo" in src.files
    train, held = replay_split(args.train) if is_replay else episode_split(states(args.train))
    test = states(args.test)
    out = {"train": args.train, "test": args.test, "steps": args.steps, "seed": args.seed,
           "train_states": len(train["action"]), "held_out_states": len(held["action"]),
           "test_states": len(test["action"]), "rows": []}  # fmt: skip
    print("| inputs | shift (cells) | train | held-out | test |")
    print("|---|---:|---:|---:|---:|")
    for which in args.inputs:
        x = inputs(train, which)
        for pad in args.shift:
            net = clone(x, train, args.steps, pad, args.seed)
            row = {"inputs": which, "shift": pad, "train": accuracy(net, x, train),
                   "held_out": accuracy(net, inputs(held, which), held),
                   "test": accuracy(net, inputs(test, which), test)}  # fmt: skip
            out["rows"].append(row)
            cells = " | ".join(f"{row[k]:.3f}" for k in ("train", "held_out", "test"))
            print(f"| {which} | {pad} | {cells} |", flush=True)
    return out


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("collect", help="A*-driven episodes -> states and A*'s actions")
    c.add_argument("--maps", default="maps/val")
    c.add_argument("--episodes", type=int, default=6)
    c.add_argument("--seed", type=int, default=5000)
    c.add_argument(
        "--astar", default="", metavar="FIELD=VALUE[,...]", help="HeuristicConfig fields"
    )
    c.add_argument("--config", default="configs/main.yaml", help="the env of this preset")
    c.add_argument("--out", required=True)
    f = sub.add_parser("fit", help="behaviour cloning on TRAIN, accuracy on held-out and --test")
    f.add_argument("train", help="a collect file or a run's checkpointed replay")
    f.add_argument("--test", required=True, help="a collect file")
    f.add_argument("--steps", type=int, default=6000)
    f.add_argument("--shift", type=int, nargs="+", default=[0])
    f.add_argument(
        "--inputs", nargs="+", default=["local"], choices=["local", "wide", "local+wide"]
    )
    f.add_argument("--seed", type=int, default=0)
    f.add_argument("--json")
    args = ap.parse_args(argv)
    if args.cmd == "collect":
        if held_out(args.maps):
            raise SystemExit(f"{args.maps}: imitation is probed on maps/train or maps/val")
        try:
            astar_cfg = HeuristicConfig(**parse_fields(args.astar))
        except ValueError as e:
            raise SystemExit(f"--astar {args.astar}: {e}") from None
        d = collect(args.maps, args.episodes, args.seed, astar_cfg, args.config)
        np.savez_compressed(args.out, **d)
        print(f"{args.out}: {len(d['action'])} states of {args.episodes} episodes on {args.maps}")
        return {"states": len(d["action"])}
    out = fit(args)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
