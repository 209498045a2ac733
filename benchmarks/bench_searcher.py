"""What the heuristic policies cost per step, beside the env step they decide on, on one core.

    python benchmarks/bench_searcher.py [--maps maps/val] [--episodes 3] [--steps 250]
                                        [--json results/bench_searcher.json] [--out results/bench_searcher.md]

Each policy (``astar_paper``: the paper's frontier baseline; ``astar_fallback``: the frontier
searcher with doors only where the LiDAR map has no way; ``astar``: the frontier searcher with
doors, its spraying and its steering; ``astar_viewpoint``: the viewpoint searcher; ``oracle``: the searcher on the
ground-truth belief) drives the same episodes (balanced protocol, seeds 0..N-1, ``--steps`` steps
each). Per policy: ``act`` [ms] median and 99th percentile, the env step [ms] median, and
evaluation steps/s (env step, belief and ``act`` together). The ratio of each policy's evaluation
speed to the paper baseline's is measured in the same run, interleaved episode by episode, on one
core with OpenCV on one thread.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402

import fireugv  # noqa: E402, F401
from fireugv.evaluate import belief_source, make_policy  # noqa: E402
from fireugv.oracle import belief_of  # noqa: E402

POLICIES = ("astar_paper", "astar_fallback", "astar", "astar_viewpoint", "oracle")


def episode(env, name: str, seed: int, index: int, steps: int) -> dict:
    u = env.unwrapped
    policy, belief = make_policy(name, seed), belief_of(belief_source(name))
    names = [s.name for s in u.specs]
    obs, _ = env.reset(seed=seed, options={"map": names[index % len(names)]})
    act_ms, env_ms, t0 = [], [], time.perf_counter()
    for _ in range(steps):
        b = belief(env)
        t = time.perf_counter()
        a = policy.act(obs, b)
        act_ms.append(1e3 * (time.perf_counter() - t))
        t = time.perf_counter()
        obs, _, terminated, truncated, _ = env.step(a)
        env_ms.append(1e3 * (time.perf_counter() - t))
        if terminated or truncated:
            break
    return {"act_ms": act_ms, "env_ms": env_ms, "wall_s": time.perf_counter() - t0}


def run(maps: str = "maps/val", episodes: int = 3, steps: int = 250, policies=POLICIES) -> dict:
    cv2.setNumThreads(1)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    env = gym.make("FireUGV-v0", maps=maps)
    rows = {p: {"act_ms": [], "env_ms": [], "wall_s": 0.0, "steps": 0} for p in policies}
    for i in range(episodes):  # interleaved: every policy on episode i before episode i + 1
        for p in policies:
            r = episode(env, p, i, i, steps)
            rows[p]["act_ms"] += r["act_ms"]
            rows[p]["env_ms"] += r["env_ms"]
            rows[p]["wall_s"] += r["wall_s"]
            rows[p]["steps"] += len(r["act_ms"])
    env.close()
    out = {}
    for p, r in rows.items():
        a, e = np.array(r["act_ms"]), np.array(r["env_ms"])
        out[p] = {"steps": r["steps"], "act_ms_median": float(np.median(a)), "act_ms_p99": float(np.percentile(a, 99)),
                  "act_ms_mean": float(a.mean()), "env_ms_median": float(np.median(e)),
                  "eval_steps_per_s": r["steps"] / r["wall_s"]}  # fmt: skip
    base = out[policies[0]]["eval_steps_per_s"]
    for p in out:
        out[p]["speed_vs_" + policies[0]] = out[p]["eval_steps_per_s"] / base
    return {"maps": maps, "episodes": episodes, "steps_per_episode": steps, "policies": out}


def table(res: dict) -> str:
    first = next(iter(res["policies"]))
    lines = [f"Heuristic policies' cost per step ({res['maps']}, {res['episodes']} episodes x up to "
             f"{res['steps_per_episode']} steps each, one core): `python benchmarks/bench_searcher.py`", "",
             f"| policy | steps | act ms median | act ms p99 | act ms mean | env step ms median | eval steps/s | vs {first} |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for p, r in res["policies"].items():
        lines.append(f"| {p} | {r['steps']} | {r['act_ms_median']:.1f} | {r['act_ms_p99']:.1f} | {r['act_ms_mean']:.1f} | "
                     f"{r['env_ms_median']:.1f} | {r['eval_steps_per_s']:.0f} | {r['speed_vs_' + first]:.2f}x |")  # fmt: skip
    return "\n".join(lines) + "\n"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--steps", type=int, default=250)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    res = run(args.maps, args.episodes, args.steps)
    text = table(res)
    print(text)
    if args.json:
        args.json.write_text(json.dumps(res, indent=2))
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
