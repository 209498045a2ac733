"""What each observation channel set costs: the env-side time to draw it, and the replay's memory.

    python benchmarks/bench_channels.py [--maps maps/val] [--steps 300]
                                        [--json results/bench_channels.json] [--out results/bench_channels.md]

Per channel set (``experiments/bc_gate.py``'s sets): the observation's time per step [ms] (median
of ``ObservationBuilder.observe`` on the beliefs of a real episode: the A* baseline drives, every
set draws the same beliefs, interleaved step by step, one core), the env step's median beside it,
and the prioritized replay's memory at the paper's 50k capacity (``replay.nbytes``, 2 envs).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402

import fireugv  # noqa: E402, F401
from fireugv.agent.frontier_baseline import FrontierBaseline  # noqa: E402
from fireugv.agent.replay import make_replay  # noqa: E402
from fireugv.observation import ObservationBuilder  # noqa: E402
from fireugv.runmeta import git_commit  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "experiments"))
from bc_gate import SETS  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--maps", default=str(ROOT / "maps" / "val"))
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--capacity", type=int, default=50_000)
    ap.add_argument("--json")
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    if args.steps < 1 or args.capacity < 1:
        ap.error("--steps, --capacity: expected at least 1")
    cv2.setNumThreads(1)
    env = gym.make("FireUGV-v0", maps=args.maps)
    u = env.unwrapped
    builders = {}
    for name, (channels, vector) in SETS.items():
        cfg = dataclasses.replace(u.cfg.observation, channels=channels, vector=vector)
        builders[name] = ObservationBuilder(cfg, u.heat.prior_u8, u.cfg.max_steps)
    obs_ms = {n: [] for n in builders}
    env_ms = []
    obs, _ = env.reset(seed=0)
    for b in builders.values():
        b.reset()
    driver, action = FrontierBaseline(), None
    for step in range(args.steps):
        belief = u.belief()
        for name, b in builders.items():
            t = time.perf_counter()
            b.observe(belief, (0.0, 0.0), step, action)
            obs_ms[name].append(1e3 * (time.perf_counter() - t))
        action = driver.act(obs, belief)
        t = time.perf_counter()
        obs, _, terminated, truncated, _ = env.step(action)
        env_ms.append(1e3 * (time.perf_counter() - t))
        if terminated or truncated:
            obs, _ = env.reset(seed=step + 1)
            for b in builders.values():
                b.reset()
    env.close()
    rows = []
    for name, (channels, _) in SETS.items():
        vsize = builders[name].vector_size
        buf = make_replay("per", args.capacity, 2, channels=len(channels), vector=vsize)
        rows.append({"set": name, "channels": len(channels), "vector": vsize,
                     "observe_ms": float(np.median(obs_ms[name])),
                     "replay_gb": buf.nbytes() / 1e9})  # fmt: skip
        del buf
    res = {"settings": vars(args), "commit": git_commit(), "env_step_ms": float(np.median(env_ms)),
           "rows": rows}  # fmt: skip
    text = table(res)
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1))
    if args.out:
        Path(args.out).write_text(text)
    return 0


def table(res: dict) -> str:
    s = res["settings"]
    lines = ["# Observation channel sets: drawing time and replay memory", "",
             f"{s['steps']} steps of the A* baseline on `{Path(s['maps']).name}`, one core; the env "
             f"step's median {res['env_step_ms']:.2f} ms (its own observation included). Replay: "
             f"prioritized, {s['capacity']:,} transitions, 2 envs.", "",
             "| channel set | grid channels | vector inputs | observe ms / step (median) | replay memory GB |",
             "|---|---:|---:|---:|---:|"]  # fmt: skip
    for r in res["rows"]:
        lines.append(f"| {r['set']} | {r['channels']} | {r['vector']} | {r['observe_ms']:.3f} | "
                     f"{r['replay_gb']:.2f} |")  # fmt: skip
    lines += ["", f"Command: `python benchmarks/bench_channels.py --steps {s['steps']}` (commit "
              f"{res['commit']})", ""]  # fmt: skip
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
