"""A quick check of the A* baseline on the train maps while it is being tuned (never on maps/test).

    python experiments/diagnostics/astar_train_check.py [--episodes 20] [--maps maps/train]
        [--config configs/main.yaml] [--compare-search] [--variant FIELD=VALUE[,FIELD=VALUE]]...
        [--workers 2]

One episode per seed 0..N-1 (map drawn by the env from the seed), 500 steps at most, in the env of
``--config``; prints one Markdown row per episode and the totals per A* variant, with how the
baseline spent its steps (``drive``: FORWARD, ``turn``: turning on the spot). The variants: the
defaults (``HeuristicConfig()``), ``--compare-search`` adds the defaults without the search goals (floor
the camera has not looked at), and each ``--variant`` the defaults with those ``HeuristicConfig`` fields
changed (``--variant lookahead=1.2,aim_tol=0.6``); every variant runs the same episodes.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from fireugv.agent.heuristic import make_heuristic, parse_fields
from fireugv.config import HeuristicConfig
from fireugv.env import FireUGVEnv
from fireugv.train import load_run_config
from fireugv.types import Action

sys.path[:0] = [
    str(Path(__file__).resolve().parent),
    str(Path(__file__).resolve().parents[1]),
]  # demos, lab
from lab import held_out  # noqa: E402


def parse_variant(text: str) -> dict:
    """``"a=1,b=true"`` -> ``{"a": 1.0, "b": True}``, each field checked against ``HeuristicConfig``."""
    try:
        return parse_fields(text)
    except ValueError as e:
        raise SystemExit(f"--variant {text}: {e}") from None


def episode(job: tuple) -> dict:
    maps, env_cfg, seed, name, fields = job
    env = FireUGVEnv(maps, env_cfg)
    obs, info = env.reset(seed=seed)
    policy, t0 = make_heuristic(HeuristicConfig(**fields)), time.perf_counter()
    drive = turn = 0
    while True:
        a = policy.act(obs, env.belief())
        drive += a == Action.FORWARD
        turn += a in (Action.TURN_LEFT, Action.TURN_RIGHT)
        obs, _, terminated, truncated, info = env.step(a)
        if terminated or truncated:
            break
    env.close()
    return {"variant": name, "seed": seed, "map": info["map"], "fires": info["fires"],
            "extinguished": info["extinguished"], "all_out": terminated, "reached_fire": info["reached_fire"],
            "collisions": info["collisions"], "steps": info["step"], "drive": int(drive), "turn": int(turn),
            "ms_per_step": 1e3 * (time.perf_counter() - t0) / info["step"]}  # fmt: skip


def run(maps="maps/train", episodes=20, config=None, variants=None, workers=2) -> list[dict]:
    """Rows of every variant (name -> HeuristicConfig fields; default: the defaults) on seeds 0..N-1."""
    env_cfg = load_run_config(config).env if config else None  # read once, not per episode
    variants = variants or {"default": {}}
    jobs = [(maps, env_cfg, seed, n, f) for n, f in variants.items() for seed in range(episodes)]
    with ProcessPoolExecutor(workers) as pool:
        return list(pool.map(episode, jobs))


def totals(rows: list[dict]) -> str:
    n, steps = len(rows), sum(r["steps"] for r in rows)
    return (f"navigation success {sum(r['reached_fire'] for r in rows)}/{n}, all fires out "
            f"{sum(r['all_out'] for r in rows)}/{n}, fires extinguished {sum(r['extinguished'] for r in rows)}/"
            f"{sum(r['fires'] for r in rows)}, collisions per episode {sum(r['collisions'] for r in rows) / n:.2f}, "
            f"steps driving {sum(r['drive'] for r in rows) / steps:.0%}, turning {sum(r['turn'] for r in rows) / steps:.0%}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default="maps/train")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument(
        "--config", default="configs/main.yaml", help="env of this preset ('' = defaults)"
    )
    ap.add_argument("--compare-search", action="store_true")
    ap.add_argument("--variant", action="append", default=[], help="FIELD=VALUE[,FIELD=VALUE]")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    if held_out(args.maps):
        raise SystemExit(f"{args.maps}: tuning runs on maps/train or maps/val only")
    variants = {"default": {}}
    if args.compare_search:
        variants["search=false"] = {"search": False}
    for v in args.variant:
        variants[v] = parse_variant(v)
    rows = run(args.maps, args.episodes, args.config, variants, args.workers)
    keys = list(rows[0])
    print("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys))
    for r in rows:
        print(
            "| "
            + " | ".join(f"{v:.1f}" if isinstance(v, float) else str(v) for v in r.values())
            + " |"
        )
    print()
    for name in variants:
        print(f"{name}: " + totals([r for r in rows if r["variant"] == name]))


if __name__ == "__main__":
    main()
