"""Heuristic policy variants side by side on the same episodes (maps/train or maps/val only).

    python experiments/diagnostics/heuristic_variants.py astar astar_viewpoint my_variant.yaml \
        --maps maps/val --episodes 12 [--seed 0] [--out /tmp/variants] [--against OTHER_OUT]

Each policy is an ``fireugv evaluate`` policy name or a ``HeuristicConfig`` YAML. Prints navigation
and extinguishing success, collisions, the failure stages and the per-map successes of each, then
each policy paired with the first on the same episodes: the episodes it wins and loses (an exact
sign test on those: McNemar's), and its mean collisions less the first's with a paired bootstrap
95 % interval. Any change to the searcher flips a quarter of the episodes either way, so a gain
smaller than that test can tell from noise is no gain. ``--against`` pairs every policy with the
first policy of another run's ``episodes.json`` (another checkout's code on the same seeds).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.stats import binomtest

from fireugv.evaluate import evaluate


def by_episode(path: Path) -> dict[str, dict]:
    """policy -> {(map, seed): episode} from an evaluation's ``episodes.json``."""
    out: dict[str, dict] = {}
    for e in json.loads(path.read_text()):
        out.setdefault(e["policy"], {})[(e["map"], e["seed"])] = e
    return out


def paired(ref: dict, other: dict, rng: np.random.Generator) -> str:
    """One line: ``other`` against ``ref`` on the episodes both ran."""
    keys = sorted(set(ref) & set(other))
    parts = [f"{len(keys)} episodes"]
    for k in ("nav", "ext"):
        a = np.array([ref[e][f"{k}_success"] for e in keys], bool)
        b = np.array([other[e][f"{k}_success"] for e in keys], bool)
        win, lose = int((b & ~a).sum()), int((a & ~b).sum())
        p = binomtest(win, win + lose).pvalue if win + lose else 1.0
        parts.append(f"{k} +{win} -{lose} (p {p:.2f})")
    d = np.array([other[e]["collisions"] - ref[e]["collisions"] for e in keys], float)
    boot = [rng.choice(d, len(d)).mean() for _ in range(2000)]
    lo, hi = np.percentile(boot, [2.5, 97.5])
    parts.append(f"collisions {d.mean():+.2f} [{lo:+.2f}, {hi:+.2f}]")
    return ", ".join(parts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policies", nargs="+")
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--episodes", type=int, default=12)
    ap.add_argument("--seed", type=int, default=0, help="first episode's seed (episode i: map i mod n)")
    ap.add_argument("--out", default="/tmp/variants")
    ap.add_argument("--against", default=None, help="another run's --out: pair with its first policy")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    if "test" in args.maps:
        raise SystemExit("tune on maps/train or maps/val only")
    res = evaluate(
        args.policies, args.maps, args.episodes, args.seed, args.out, workers=args.workers, progress=False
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
    runs = by_episode(Path(args.out) / "episodes.json")
    rng = np.random.default_rng(0)
    if args.against:
        other = by_episode(Path(args.against) / "episodes.json")
        ref_name = next(iter(other))
        for p in args.policies:
            print(f"{p} against {ref_name} of {args.against}: {paired(other[ref_name], runs[p], rng)}")
    for p in args.policies[1:]:
        print(f"{p} against {args.policies[0]}: {paired(runs[args.policies[0]], runs[p], rng)}")


if __name__ == "__main__":
    main()
