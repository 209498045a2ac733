"""How often a DQN's greedy action is A*'s: on the demonstrations it trained on, and on fresh ones.

    python experiments/diagnostics/demo_agreement.py POLICY.pt [--replay RUN/checkpoints/replay_*.npz]
                                         [--maps maps/val] [--episodes 6] [--seed 5000]
                                         [--astar FIELD=VALUE,...] [--json OUT.json]

The A* baseline drives ``--episodes`` episodes on ``--maps`` in the policy's own env; at each of its
states the policy's greedy action (over the actions its shield allows, as it acts) is compared with
A*'s. With ``--replay`` (a run's checkpointed replay), the same is done on a sample of the
demonstration transitions the policy was trained on. A policy that matches A* far better on the
replay's states than on fresh ones has learned those states, not the rule behind them. Part of the
gap is A*'s own memory (its plan, its stuck counter), which no single observation shows. ``--astar``
sets ``HeuristicConfig`` fields, to compare with the A* that made a run's demonstrations
(``sight=0,spray_patience=0`` for a run whose demonstrator had no sight lines). maps/test is refused.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.agent.demo import expert_steps
from fireugv.agent.dqn import obs_to_arrays
from fireugv.agent.heuristic import make_heuristic, parse_fields
from fireugv.agent.policy import DQNPolicy
from fireugv.config import HeuristicConfig
from fireugv.types import Action

sys.path[:0] = [
    str(Path(__file__).resolve().parent),
    str(Path(__file__).resolve().parents[1]),
]  # demos, lab
from demos import saved_demonstrations  # noqa: E402
from lab import held_out  # noqa: E402

N_ACTIONS = len(Action)


def greedy(pol: DQNPolicy, grid: np.ndarray, vector: np.ndarray, chunk: int = 512) -> np.ndarray:
    """``pol.greedy`` over [N] states, ``chunk`` at a time."""
    parts = [pol.greedy(grid[i : i + chunk], vector[i : i + chunk])
             for i in range(0, len(grid), chunk)]  # fmt: skip
    return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)


def agreement(expert: np.ndarray, chosen: np.ndarray) -> dict:
    """Share of states where ``chosen`` is ``expert``'s action, per expert action too, and the
    confusion counts ``[expert][chosen]``."""
    conf = np.zeros((N_ACTIONS, N_ACTIONS), dtype=int)
    np.add.at(conf, (expert, chosen), 1)
    per = {Action(a).name: (round(float(conf[a, a] / conf[a].sum()), 3), int(conf[a].sum()))
           for a in range(N_ACTIONS) if conf[a].sum()}  # fmt: skip
    return {"states": int(len(expert)),
            "agreement": round(float((expert == chosen).mean()), 3) if len(expert) else None,
            "per_expert_action": per, "confusion": conf.tolist()}  # fmt: skip


def fresh_states(pol: DQNPolicy, maps: str, episodes: int, seed: int, astar_cfg: HeuristicConfig):
    """(grid, vector, A* action) at every state of ``episodes`` A*-driven episodes."""
    env = gym.make("FireUGV-v0", maps=maps, config=pol.config.env)
    seeds = range(seed, seed + episodes)
    steps = [
        (*obs_to_arrays(obs, pol.obs_cfg), a)
        for obs, _, a in expert_steps(env, make_heuristic(astar_cfg), seeds)
    ]
    env.close()
    grid, vel, act = zip(*steps)
    return np.concatenate(grid), np.concatenate(vel), np.array(act, dtype=np.int64)


def replay_demos(path: str, n: int, seed: int):
    """(grid, vector, action) of up to ``n`` demonstration transitions of a saved replay."""
    streams = saved_demonstrations(path)
    d = {k: np.concatenate([s[k] for s in streams]) for k in ("grid", "vector", "action")}
    if not len(d["action"]):
        raise SystemExit(f"{path}: the replay holds no demonstration transitions")
    idx = np.sort(np.random.default_rng(seed).choice(len(d["action"]), min(n, len(d["action"])),
                                                     replace=False))  # fmt: skip
    return d["grid"][idx], d["vector"][idx], d["action"][idx]


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy")
    ap.add_argument("--replay", help="a run's checkpointed replay (checkpoints/replay_*.npz)")
    ap.add_argument("--replay-sample", type=int, default=4000)
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--episodes", type=int, default=6)
    ap.add_argument("--seed", type=int, default=5000)
    ap.add_argument("--astar", default="", metavar="FIELD=VALUE[,...]",
                    help="the A*'s HeuristicConfig fields, as the run's demonstrator had them "
                    "(sight=0,spray_patience=0: A* without sight lines)")  # fmt: skip
    ap.add_argument("--json", help="also write the numbers here")
    args = ap.parse_args(argv)
    if held_out(args.maps):
        raise SystemExit(f"{args.maps}: agreement is read on maps/train or maps/val")
    try:
        astar_cfg = HeuristicConfig(**parse_fields(args.astar))
    except ValueError as e:
        raise SystemExit(f"--astar {args.astar}: {e}") from None
    pol = DQNPolicy(args.policy)
    out = {"policy": args.policy, "maps": args.maps, "episodes": args.episodes,
           "seed": args.seed, "astar": dataclasses.asdict(astar_cfg)}  # fmt: skip
    g, v, a = fresh_states(pol, args.maps, args.episodes, args.seed, astar_cfg)
    out["fresh"] = agreement(a, greedy(pol, g, v))
    if args.replay:
        g, v, a = replay_demos(args.replay, args.replay_sample, args.seed)
        out["replay"] = {"file": args.replay, **agreement(a, greedy(pol, g, v))}
    print(f"| states | count | agreement with A* | {' | '.join(x.name for x in Action)} |")
    print("|---|---:|---:|" + "---:|" * N_ACTIONS)
    for key in ("replay", "fresh"):
        if key in out:
            r = out[key]
            per = r["per_expert_action"]
            cells = [f"{per[x.name][0]:.2f} ({per[x.name][1]})" if x.name in per else "-"
                     for x in Action]  # fmt: skip
            label = "replay demonstrations" if key == "replay" else f"fresh A* on {args.maps}"
            print(f"| {label} | {r['states']} | {r['agreement']:.2f} | {' | '.join(cells)} |")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
