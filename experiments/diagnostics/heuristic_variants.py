"""Heuristic policy variants side by side on the same episodes (maps/train or maps/val only).

    python experiments/diagnostics/heuristic_variants.py astar astar_viewpoint my_variant.yaml \
        --maps maps/val --episodes 12 [--out /tmp/variants]

Each policy is an ``fireugv evaluate`` policy name or a ``HeuristicConfig`` YAML. Prints navigation
and extinguishing success, collisions, the failure stages and the per-map successes of each.
"""

from __future__ import annotations

import argparse

from fireugv.evaluate import evaluate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policies", nargs="+")
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--episodes", type=int, default=12)
    ap.add_argument("--out", default="/tmp/variants")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    if "test" in args.maps:
        raise SystemExit("tune on maps/train or maps/val only")
    res = evaluate(
        args.policies, args.maps, args.episodes, 0, args.out, workers=args.workers, progress=False
    )
    for p in args.policies:
        s = res[p]
        fails = ", ".join(f"{k}: {v}" for k, v in s["failures"].items() if v)
        maps = " ".join(
            f"{m} {100 * v['nav_success']:.0f}/{100 * v['ext_success']:.0f}"
            for m, v in s["per_map"].items()
        )
        print(
            f"{p}: nav {100 * s['nav_success']:.0f} %, ext {100 * s['ext_success']:.0f} %, "
            f"coll {s['collisions_per_episode']:.2f} | {fails} | {maps}"
        )


if __name__ == "__main__":
    main()
