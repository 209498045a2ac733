"""How well the DQN's network can imitate A* at all: behaviour cloning on a run's demonstrations.

    python experiments/bc_probe.py RUN/checkpoints/replay_*.npz --fresh STATES.npz
                                   [--steps 6000] [--shift 0 3] [--seed 0] [--json OUT.json]

The Q-network (``fireugv.agent.networks.QNetwork``) is trained as a classifier of A*'s action
(cross-entropy, Adam 1e-4, batch 32) on the newest 80 % of the replay's demonstration transitions,
in each env stream's write order; the oldest 20 % are held out (other episodes). Each ``--shift``
value trains one network, with random shifts of up to that many cells as augmentation (edge-padded,
as DrQ does for pixels; 0 = none). Reported: accuracy on the training part, the held-out part, and
fresh A* states (``experiments/demo_agreement.py --save-states``). Accuracy on fresh states is the
most any observation-only imitation of this A* gets from this data; part of what it misses is A*'s
own memory (its plan, its stuck counter), which no single observation shows.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from fireugv.agent.networks import QNetwork
from fireugv.types import Action


def demo_split(path: str, held_out: float = 0.2):
    """((grid, velocity, action) of the newest ``1 - held_out``, the same of the oldest
    ``held_out``) of a saved replay's demonstration transitions, per env stream in write order."""
    z = np.load(path)
    rows, envs = z["ready"].shape
    train, test = [], []
    for e in range(envs):
        order = (np.arange(rows) + z["cursor"][e]) % rows  # oldest first (the ring's next write)
        idx = order[z["ready"][order, e] & z["demo"][order, e]]
        k = int(round(len(idx) * held_out))
        test += [(r, e) for r in idx[:k]]
        train += [(r, e) for r in idx[k:]]
    if not train or not test:
        raise SystemExit(
            f"{path}: too few demonstration transitions to split ({len(train) + len(test)})"
        )

    def take(pairs):
        r, e = np.array(pairs).T
        return z["grid"][r, e], z["velocity"][r, e], z["action"][r, e]

    return take(train), take(test)


def shift(grid: np.ndarray, pad: int, rng: np.random.Generator) -> np.ndarray:
    """Each of ``grid`` [N, C, H, W] moved by its own random offset of up to ``pad`` cells
    (edge-padded, then cropped back to H x W)."""
    if pad == 0:
        return grid
    n, _, h, w = grid.shape
    padded = np.pad(grid, ((0, 0), (0, 0), (pad, pad), (pad, pad)), mode="edge")
    dy, dx = rng.integers(0, 2 * pad + 1, (2, n))
    return np.stack([padded[i, :, dy[i] : dy[i] + h, dx[i] : dx[i] + w] for i in range(n)])


def accuracy(net: QNetwork, grid, velocity, action, chunk: int = 512) -> float:
    with torch.no_grad():
        q = [net(torch.from_numpy(grid[i : i + chunk]), torch.from_numpy(velocity[i : i + chunk]))
             for i in range(0, len(grid), chunk)]  # fmt: skip
    return round(float((torch.cat(q).argmax(1).numpy() == action).mean()), 3)


def clone(train, steps: int, pad: int, seed: int) -> QNetwork:
    g, v, a = train
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    net = QNetwork(len(Action), g.shape[-1])
    opt = torch.optim.Adam(net.parameters(), lr=1e-4)
    for _ in range(steps):
        i = rng.integers(0, len(a), 32)
        logits = net(torch.from_numpy(shift(g[i], pad, rng)), torch.from_numpy(v[i]))
        loss = F.cross_entropy(logits, torch.from_numpy(a[i]))
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    return net


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("replay")
    ap.add_argument("--fresh", required=True, help="demo_agreement.py --save-states output")
    ap.add_argument("--steps", type=int, default=6000)
    ap.add_argument("--shift", type=int, nargs="+", default=[0, 3])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    train, test = demo_split(args.replay)
    f = np.load(args.fresh)
    fresh = f["grid"], f["velocity"], f["action"]
    out = {"replay": args.replay, "fresh": args.fresh, "steps": args.steps, "seed": args.seed,
           "train_states": len(train[2]), "held_out_states": len(test[2]),
           "fresh_states": len(fresh[2]), "rows": []}  # fmt: skip
    print("| shift (cells) | train | held-out demonstrations | fresh A* states |")
    print("|---:|---:|---:|---:|")
    for pad in args.shift:
        net = clone(train, args.steps, pad, args.seed)
        row = {"shift": pad, "train": accuracy(net, *train), "held_out": accuracy(net, *test),
               "fresh": accuracy(net, *fresh)}  # fmt: skip
        out["rows"].append(row)
        print(
            f"| {pad} | {row['train']:.3f} | {row['held_out']:.3f} | {row['fresh']:.3f} |",
            flush=True,
        )
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
