"""The heuristic searchers against each other and against the task's parts, on the balanced protocol.

    python experiments/searcher.py [--val-episodes 30] [--test-episodes 50] [--out results/searcher]

1. ``val``: ``astar`` (frontier search, through the door leaves the camera saw where the LiDAR map
   has no way and to a known fire every time, steering by the clear headings: the default),
   ``astar_fallback`` (the same with doors only where the LiDAR map has no way, the fire's plan
   too, and turns toward the target's side), ``astar_paper`` (the paper's frontier baseline, LiDAR
   map only) and
   ``astar_viewpoint`` (the camera-viewpoint searcher) on maps/val, with the failure stages of
   their misses side by side: what to build next is chosen here, never on maps/test.
2. ``fires_val``: ``astar`` with the true fires painted into its heat belief (``astar_fires``)
   and the ``oracle`` on maps/val: search taken out, what approach, doors, carts and spraying lose.
3. ``test``: ``astar``, ``astar_paper`` and ``astar_viewpoint`` on maps/test (seeds 0..N-1), clear air, the maps' doors
   and carts; and the ``oracle`` on the same episodes for each one's fraction of the ceiling.
4. ``fires_test``: ``astar_fires`` on the same maps/test episodes (approach, doors, carts and
   spraying against the oracle's).

Each evaluation is ``fireugv evaluate``'s folder under ``--out``; ``--runs`` redoes only the named
ones (the others are read back from their folders); ``--out/README.md`` holds the tables.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from fireugv.evaluate import evaluate
from fireugv.failures import CATEGORIES

RUNS = ("val", "fires_val", "test", "fires_test")


def run(val_episodes: int = 30, test_episodes: int = 50, out: str = "results/searcher", workers: int = 2,
        max_steps: int = 500, progress: bool = True, runs=RUNS) -> dict:  # fmt: skip
    from fireugv.config import EnvConfig

    cfg = EnvConfig(max_steps=max_steps)
    out = Path(out)
    plan = {
        "val": (["astar", "astar_fallback", "astar_paper", "astar_viewpoint"], "maps/val", val_episodes),
        "fires_val": (["astar_fires", "oracle"], "maps/val", val_episodes),
        "test": (["astar", "astar_paper", "astar_viewpoint", "oracle"], "maps/test", test_episodes),
        "fires_test": (["astar_fires"], "maps/test", test_episodes),
    }
    report = {}
    for name, (policies, maps, n) in plan.items():
        if name in runs:
            res = evaluate(
                policies, maps, n, 0, out / name, workers=workers, config=cfg, progress=progress
            )
        elif (out / name / "results.json").is_file():
            res = json.loads((out / name / "results.json").read_text())
        else:
            continue
        report[name] = {"maps": maps, "episodes": n, **{p: res[p] for p in policies}}
    for name, oracle_run in (("fires_val", "fires_val"), ("fires_test", "test")):
        if name in report and "oracle" in report.get(oracle_run, {}):
            report[name]["given_oracle_success"] = given_oracle(out / name, out / oracle_run)
    (out / "searcher.json").write_text(json.dumps(report, indent=2))
    (out / "README.md").write_text(markdown(report))
    return report


def given_oracle(folder: Path, oracle_folder: Path) -> dict:
    """Of the episodes the oracle put every fire out in, how many ``astar_fires`` did too (and
    reached a fire in): the gate on approach and spraying before search is judged."""
    eps = json.loads((folder / "episodes.json").read_text())
    ora = {
        e["seed"]: e
        for e in json.loads((oracle_folder / "episodes.json").read_text())
        if e["policy"] == "oracle"
    }
    mine = [
        e for e in eps if e["policy"] == "astar_fires" and ora.get(e["seed"], {}).get("ext_success")
    ]
    return {"oracle_successes": len(mine), "ext_success": sum(e["ext_success"] for e in mine),
            "nav_success": sum(e["nav_success"] for e in mine)}  # fmt: skip


def markdown(report: dict) -> str:
    def pct(r, k):
        return f"{100 * r[k]:.0f} % [{100 * r[k + '_ci'][0]:.0f}, {100 * r[k + '_ci'][1]:.0f}]"

    lines = ["# The heuristic searchers", "",
             "Written by `python experiments/searcher.py` (balanced protocol: episode i on map i mod n, "
             "seed i; 500 steps; clear air, the maps' doors and carts).", ""]  # fmt: skip
    for name, r in report.items():
        policies = [k for k in r if k not in ("maps", "episodes", "given_oracle_success")]
        lines += [f"## {name}: {r['maps']}, {r['episodes']} episodes", "",
                  "| policy | navigation | extinguishing | TTE s (successes) | collisions / ep | "
                  + " | ".join(CATEGORIES) + " |", "|---|---:|---:|---:|---:|" + "---:|" * len(CATEGORIES)]  # fmt: skip
        for p in policies:
            s = r[p]
            tte = f"{s['tte_mean']:.1f}" if s["tte_mean"] == s["tte_mean"] else "—"
            lines.append(f"| {p} | {pct(s, 'nav_success')} | {pct(s, 'ext_success')} | {tte} | "
                         f"{s['collisions_per_episode']:.2f} | " + " | ".join(str(s["failures"][c]) for c in CATEGORIES) + " |")  # fmt: skip
        o = r.get("oracle") or report.get(name.replace("fires_", ""), {}).get("oracle")
        if o is not None:
            for p in policies:
                if p != "oracle" and o["ext_success"] > 0:
                    lines.append(f"\n{p}: {100 * r[p]['nav_success'] / max(o['nav_success'], 1e-9):.0f} % of the "
                                 f"oracle's navigation, {100 * r[p]['ext_success'] / o['ext_success']:.0f} % of its "
                                 "extinguishing.")  # fmt: skip
        g = r.get("given_oracle_success")
        if g:
            lines.append(f"\nOf the {g['oracle_successes']} episodes the oracle put every fire out in, astar_fires "
                         f"reached a fire in {g['nav_success']} and put every fire out in {g['ext_success']} "
                         f"({100 * g['ext_success'] / max(g['oracle_successes'], 1):.0f} %).")  # fmt: skip
        lines.append("")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description="The heuristic searchers on maps/val and maps/test.")
    ap.add_argument("--val-episodes", type=int, default=30)
    ap.add_argument("--test-episodes", type=int, default=50)
    ap.add_argument("--out", default="results/searcher")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--runs", nargs="+", choices=RUNS, default=list(RUNS), help="redo only these")
    args = ap.parse_args()
    run(args.val_episodes, args.test_episodes, args.out, args.workers, runs=args.runs)
    print((Path(args.out) / "README.md").read_text())


if __name__ == "__main__":
    main()
