"""A quick check of the A* baseline on the train maps while it is being tuned (never on maps/test).

    python experiments/astar_train_check.py [--episodes 20] [--maps maps/train]
        [--config configs/main.yaml] [--compare-search] [--workers 2]

One episode per seed 0..N-1 (map drawn by the env from the seed), 500 steps at most, in the env of
``--config``; prints one Markdown row per episode and the totals. ``--compare-search`` runs the same
episodes twice, with and without the search goals (floor the camera has not looked at), and prints
both totals.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

from fireugv.agent.astar import AStarConfig, AStarPolicy
from fireugv.env import FireUGVEnv
from fireugv.train import load_run_config


def episode(job: tuple) -> dict:
    maps, env_cfg, seed, search = job
    env = FireUGVEnv(maps, env_cfg)
    obs, info = env.reset(seed=seed)
    policy, t0 = AStarPolicy(AStarConfig(search=search)), time.perf_counter()
    while True:
        obs, _, terminated, truncated, info = env.step(policy.act(obs, env.belief()))
        if terminated or truncated:
            break
    env.close()
    return {"search": search, "seed": seed, "map": info["map"], "fires": info["fires"],
            "extinguished": info["extinguished"], "all_out": terminated, "reached_fire": info["reached_fire"],
            "collisions": info["collisions"], "steps": info["step"],
            "ms_per_step": 1e3 * (time.perf_counter() - t0) / info["step"]}  # fmt: skip


def run(maps="maps/train", episodes=20, config=None, searches=(True,), workers=2) -> list[dict]:
    env_cfg = load_run_config(config).env if config else None  # read once, not per episode
    jobs = [(maps, env_cfg, seed, s) for s in searches for seed in range(episodes)]
    with ProcessPoolExecutor(workers) as pool:
        return list(pool.map(episode, jobs))


def totals(rows: list[dict]) -> str:
    n = len(rows)
    return (f"navigation success {sum(r['reached_fire'] for r in rows)}/{n}, all fires out "
            f"{sum(r['all_out'] for r in rows)}/{n}, fires extinguished {sum(r['extinguished'] for r in rows)}/"
            f"{sum(r['fires'] for r in rows)}, collisions per episode {sum(r['collisions'] for r in rows) / n:.2f}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default="maps/train")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument(
        "--config", default="configs/main.yaml", help="env of this preset ('' = defaults)"
    )
    ap.add_argument("--compare-search", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    if "test" in args.maps or "holdout" in args.maps:
        raise SystemExit(f"{args.maps}: tuning runs on maps/train or maps/val only")
    searches = (False, True) if args.compare_search else (True,)
    rows = run(args.maps, args.episodes, args.config, searches, args.workers)
    keys = list(rows[0])
    print("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys))
    for r in rows:
        print(
            "| "
            + " | ".join(f"{v:.1f}" if isinstance(v, float) else str(v) for v in r.values())
            + " |"
        )
    print()
    for s in searches:
        print(
            f"search goals {'on' if s else 'off'}: " + totals([r for r in rows if r["search"] == s])
        )


if __name__ == "__main__":
    main()
