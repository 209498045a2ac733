"""The heuristic searchers against each other and against the task's parts, on the balanced protocol.

    python experiments/searcher.py [--val-episodes 30] [--test-episodes 50] [--out results/searcher]

1. ``val``: ``astar`` (the camera-viewpoint searcher, the default) and ``astar_paper`` (the paper's
   frontier baseline) on maps/val, with the failure stages of their misses side by side: what to
   build next is chosen here, never on maps/test.
2. ``fires_val``: the searcher with the true fires painted into its heat belief (``astar_fires``)
   and the ``oracle`` on maps/val: search taken out, what approach, doors, carts and spraying lose.
3. ``test``: ``astar`` and ``astar_paper`` on maps/test (seeds 0..N-1), clear air, the maps' doors
   and carts; and the ``oracle`` on the same episodes for each one's fraction of the ceiling.

Each evaluation is ``fireugv evaluate``'s folder under ``--out``; ``--out/README.md`` holds the tables.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from fireugv.evaluate import evaluate
from fireugv.failures import CATEGORIES


def run(val_episodes: int = 30, test_episodes: int = 50, out: str = "results/searcher", workers: int = 2,
        max_steps: int = 500, progress: bool = True) -> dict:  # fmt: skip
    from fireugv.config import EnvConfig

    cfg = EnvConfig(max_steps=max_steps)
    out = Path(out)
    runs = {
        "val": (["astar", "astar_paper"], "maps/val", val_episodes),
        "fires_val": (["astar_fires", "oracle"], "maps/val", val_episodes),
        "test": (["astar", "astar_paper", "oracle"], "maps/test", test_episodes),
    }
    report = {}
    for name, (policies, maps, n) in runs.items():
        res = evaluate(policies, maps, n, 0, out / name, workers=workers, config=cfg, progress=progress)
        report[name] = {"maps": maps, "episodes": n, **{p: res[p] for p in policies}}
    (out / "searcher.json").write_text(json.dumps(report, indent=2))
    (out / "README.md").write_text(markdown(report))
    return report


def markdown(report: dict) -> str:
    def pct(r, k):
        return f"{100 * r[k]:.0f} % [{100 * r[k + '_ci'][0]:.0f}, {100 * r[k + '_ci'][1]:.0f}]"

    lines = ["# The heuristic searchers", "",
             "Written by `python experiments/searcher.py` (balanced protocol: episode i on map i mod n, "
             "seed i; 500 steps; clear air, the maps' doors and carts).", ""]  # fmt: skip
    for name, r in report.items():
        policies = [k for k in r if k not in ("maps", "episodes")]
        lines += [f"## {name}: {r['maps']}, {r['episodes']} episodes", "",
                  "| policy | navigation | extinguishing | TTE s (successes) | collisions / ep | "
                  + " | ".join(CATEGORIES) + " |", "|---|---:|---:|---:|---:|" + "---:|" * len(CATEGORIES)]  # fmt: skip
        for p in policies:
            s = r[p]
            tte = f"{s['tte_mean']:.1f}" if s["tte_mean"] == s["tte_mean"] else "—"
            lines.append(f"| {p} | {pct(s, 'nav_success')} | {pct(s, 'ext_success')} | {tte} | "
                         f"{s['collisions_per_episode']:.2f} | " + " | ".join(str(s["failures"][c]) for c in CATEGORIES) + " |")  # fmt: skip
        if "oracle" in policies:
            o = r["oracle"]
            for p in policies:
                if p != "oracle" and o["ext_success"] > 0:
                    lines.append(f"\n{p}: {100 * r[p]['nav_success'] / max(o['nav_success'], 1e-9):.0f} % of the "
                                 f"oracle's navigation, {100 * r[p]['ext_success'] / o['ext_success']:.0f} % of its "
                                 "extinguishing.")  # fmt: skip
        lines.append("")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description="The heuristic searchers on maps/val and maps/test.")
    ap.add_argument("--val-episodes", type=int, default=30)
    ap.add_argument("--test-episodes", type=int, default=50)
    ap.add_argument("--out", default="results/searcher")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    run(args.val_episodes, args.test_episodes, args.out, args.workers)
    print((Path(args.out) / "README.md").read_text())


if __name__ == "__main__":
    main()
