"""A quick check of the A* baseline on the train maps while it is being tuned (not the evaluation:
``fireugv evaluate`` with the paper's metrics and statistics is still to come in issue 4).

    python experiments/astar_train_check.py [--episodes 10] [--maps maps/train]

One episode per seed 0..N-1 (map drawn by the env from the seed), 500 steps at most; prints one
Markdown row per episode and the totals.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.agent.astar import AStarPolicy


def run(maps: str = "maps/train", episodes: int = 10) -> list[dict]:
    rows = []
    for seed in range(episodes):
        env = gym.make("FireUGV-v0", maps=maps)
        obs, info = env.reset(seed=seed)
        policy, t0 = AStarPolicy(), time.perf_counter()
        while True:
            obs, _, terminated, truncated, info = env.step(policy.act(obs, env.unwrapped.belief()))
            if terminated or truncated:
                break
        rows.append({"seed": seed, "map": info["map"], "fires": info["fires"], "extinguished": info["extinguished"],
                     "all_out": terminated, "reached_fire": info["reached_fire"], "collisions": info["collisions"],
                     "steps": info["step"], "ms_per_step": 1e3 * (time.perf_counter() - t0) / info["step"]})  # fmt: skip
        env.close()
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default="maps/train")
    ap.add_argument("--episodes", type=int, default=10)
    args = ap.parse_args()
    rows = run(args.maps, args.episodes)
    keys = list(rows[0])
    print("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys))
    for r in rows:
        print(
            "| "
            + " | ".join(f"{v:.1f}" if isinstance(v, float) else str(v) for v in r.values())
            + " |"
        )
    n = len(rows)
    print(f"\nnavigation success {sum(r['reached_fire'] for r in rows)}/{n}, all fires out {sum(r['all_out'] for r in rows)}/{n}, "
          f"fires extinguished {sum(r['extinguished'] for r in rows)}/{sum(r['fires'] for r in rows)}, "
          f"collisions per episode {sum(r['collisions'] for r in rows) / n:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
