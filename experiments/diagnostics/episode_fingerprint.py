"""Fingerprints of fixed-seed episodes, to check that a refactor keeps behaviour bit-for-bit.

    python experiments/diagnostics/episode_fingerprint.py --out /tmp/before.json
    python experiments/diagnostics/episode_fingerprint.py --check /tmp/before.json

Each episode (``fireugv.evaluate.run_episode``, the evaluation's own code path) is reduced to a
SHA-256 of its every robot position, its return, steps, collisions and water; a policy's rows are
one per (map folder, seed). ``--check`` reruns the stored file's episodes and prints SAME or DIFF
per episode, exit status 1 on any DIFF. The default policies are the A* baseline, the viewpoint
searcher and the shipped DQN (``models/fireugv_dqn.pt``), all in the env the DQN was trained in;
maps/train and maps/val only.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

import numpy as np

from fireugv.agent.policy import load_checkpoint
from fireugv.config import EnvConfig
from fireugv.evaluate import run_episode

ROOT = Path(__file__).resolve().parents[2]
POLICIES = ("astar", "astar_viewpoint", str(ROOT / "models/fireugv_dqn.pt"))
MAPS = (str(ROOT / "maps/train"), str(ROOT / "maps/val"))


def fingerprint(policy: str, maps: str, episode: int, config: EnvConfig) -> dict:
    """One episode's outcome and the hash of its trajectory."""
    e = run_episode({"policy": policy, "maps": maps, "seed": 1000 + episode, "episode": episode,
                     "config": config})  # fmt: skip
    h = hashlib.sha256(np.asarray(e["path"], dtype=np.float64).tobytes())
    h.update(json.dumps([e["return"], e["steps"], e["collisions"], e["water_used"]]).encode())
    return {"policy": Path(policy).name, "maps": Path(maps).name, "episode": episode,
            "map": e["map"], "steps": e["steps"], "return": e["return"], "sha256": h.hexdigest()}  # fmt: skip


def train_fingerprint(steps: int = 1200) -> dict:
    """A short lockstep training run of ``configs/main.yaml`` (bit-for-bit reproducible): the hash
    of its train.csv (returns, losses, Q, updates; not the timings)."""
    import csv
    import tempfile

    from fireugv.train import Trainer, load_run_config

    cfg = load_run_config(ROOT / "configs/main.yaml", {"train": {
        "steps": steps, "learning_starts": 400, "log_every": 200, "overlap": False, "eval_every": 0, "n_envs": 2,
        "collectors": 1, "checkpoint_every": steps, "save_replay": False}})  # fmt: skip
    keep = (
        "step",
        "episodes",
        "ep_return",
        "ep_length",
        "loss",
        "q_mean",
        "epsilon",
        "beta",
        "updates",
    )
    with tempfile.TemporaryDirectory() as tmp:
        Trainer(cfg, tmp).run()
        rows = list(csv.DictReader((Path(tmp) / "train.csv").open()))
    h = hashlib.sha256(json.dumps([[r[k] for k in keep] for r in rows]).encode())
    return {"policy": "train", "maps": "train", "episode": 0, "map": "-", "steps": steps,
            "return": 0.0, "sha256": h.hexdigest()}  # fmt: skip


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--out", help="write the fingerprints here")
    ap.add_argument("--check", help="compare with the fingerprints stored in this file")
    ap.add_argument("--episodes", type=int, default=3, help="episodes per policy and map folder")
    ap.add_argument("--train", action="store_true", help="also a short lockstep training run's log")
    args = ap.parse_args()
    config = load_checkpoint(POLICIES[-1])[
        "run_config"
    ].env  # the env the shipped DQN was trained in
    rows = [
        fingerprint(p, m, i, config) for p in POLICIES for m in MAPS for i in range(args.episodes)
    ]
    if args.train:
        rows.append(train_fingerprint())
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1))
    if not args.check:
        for r in rows:
            print(
                r["policy"],
                r["maps"],
                r["episode"],
                r["map"],
                r["steps"],
                f"{r['return']:.3f}",
                r["sha256"][:12],
            )
        return 0
    old = {
        (r["policy"], r["maps"], r["episode"]): r for r in json.loads(Path(args.check).read_text())
    }
    differ = 0
    for r in rows:
        o = old.get((r["policy"], r["maps"], r["episode"]))
        same = o is not None and o["sha256"] == r["sha256"]
        differ += not same
        print(
            "SAME" if same else "DIFF", r["policy"], r["maps"], r["episode"], r["map"], r["steps"]
        )
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
