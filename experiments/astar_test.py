"""The A* baseline on maps/test: 50 episodes (10 per map) in clear air, heavy smoke and random doors.

    python experiments/astar_test.py [--episodes 50] [--workers 2] [--out results/astar_test]

Each condition is one ``fireugv evaluate --policy astar --maps maps/test --episodes N --seed 0``
(the same episode seeds in every condition) with the env option it names; writes each run's folder
(results.json/md, PNGs) under ``--out`` and a summary table, next to the paper's heuristic baseline
(78 % navigation, 65 % extinguishing, 0.35 collisions per episode), into ``--out/README.md``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from fireugv.config import EnvConfig
from fireugv.env import with_options
from fireugv.evaluate import evaluate

CONDITIONS = {  # name -> (env options, what it means)
    "clear": ({"smoke": 0.0}, "clear air (no smoke), doors as each map says"),
    "heavy_smoke": ({"smoke": 3.0}, "3x every map's smoke emission"),
    "random_doors": ({"smoke": 0.0, "doors": "random"}, "every door opens and closes at random"),
}
PAPER = {"nav_success": 0.78, "ext_success": 0.65, "collisions_per_episode": 0.35}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=50)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--maps", default="maps/test")
    ap.add_argument("--out", default="results/astar_test")
    ap.add_argument("--only", nargs="*", default=list(CONDITIONS), choices=list(CONDITIONS))
    args = ap.parse_args()
    out = Path(args.out)
    rows = {}
    for name in args.only:
        opts, _ = CONDITIONS[name]
        cfg = with_options(EnvConfig(), **opts)
        res = evaluate(
            ["astar"], args.maps, args.episodes, 0, out / name, workers=args.workers, config=cfg
        )
        rows[name] = res["astar"]
    for name in CONDITIONS:  # keep conditions run earlier
        f = out / name / "results.json"
        if name not in rows and f.is_file():
            rows[name] = json.loads(f.read_text())["astar"]
    lines = [
        "| condition | episodes | navigation success | extinguishing success | TTE s (successes) | "
        "TTE s (failures at 125 s) | collisions / episode | water l |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    pct = lambda v, ci: f"{100 * v:.0f} % [{100 * ci[0]:.0f}, {100 * ci[1]:.0f}]"  # noqa: E731
    num = lambda v, ci: f"{v:.2f} [{ci[0]:.2f}, {ci[1]:.2f}]"  # noqa: E731
    for name, r in rows.items():
        lines.append(
            f"| {name} | {r['episodes']} | {pct(r['nav_success'], r['nav_success_ci'])} | "
            f"{pct(r['ext_success'], r['ext_success_ci'])} | {num(r['tte_mean'], r['tte_mean_ci'])} | "
            f"{num(r['tte_with_failures_mean'], r['tte_with_failures_ci'])} | "
            f"{num(r['collisions_per_episode'], r['collisions_per_episode_ci'])} | {r['water_used_mean']:.1f} |"
        )
    lines.append(
        f"| paper's heuristic baseline | — | {100 * PAPER['nav_success']:.0f} % | "
        f"{100 * PAPER['ext_success']:.0f} % | — | — | {PAPER['collisions_per_episode']:.2f} | — |"
    )
    text = "# A* baseline on maps/test\n\n" + "\n".join(
        f"- `{k}`: {v[1]}" for k, v in CONDITIONS.items()
    )
    text += "\n\n" + "\n".join(lines) + "\n\n95 % intervals: Wilson for rates, t for means.\n"
    text += f"Command: `python experiments/astar_test.py --episodes {args.episodes}`\n"
    (out / "README.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
