"""The task's ceiling: what a policy that knows everything reaches within the step limit.

    python experiments/task_ceiling.py [--sets train val test] [--episodes 50 30 50] [--out results/task_ceiling]

The ``oracle`` policy (``fireugv.evaluate.HEURISTICS``) is the heuristic searcher on a labelled
ground-truth belief (``fireugv.oracle.oracle_belief``): the true building with its door leaves and
carts where they are, the door leaves that move and the carts marked as clearing, the true burning
fires and the true pose. It plans the shortest path, drives it with the searcher's controller,
waits at a closed door it knows will open, and sprays with the fire kept in the cone until it is
out. On each map set, on the balanced protocol (episode i on map i mod n, seed i), it gives the
best navigation and extinguishing success any policy can expect in 500 steps, and its TTE.

Beside it, per episode, the spawn-to-fire path length round the static building
(``fireugv.geodesic``, doors that move counted open) and the least steps that path takes at full
speed plus the steps a fire takes to go out under full spray: an oracle miss whose least steps
exceed the limit is one no faster route could have avoided (``unavoidable``); any other miss is
the oracle's own (its failure stage from ``fireugv.failures`` says where).

Writes ``--out/<set>/`` (``fireugv evaluate``'s files), ``--out/ceiling.json`` and
``--out/README.md`` (per set and map: episodes, success with 95 % intervals, TTE, path lengths).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from fireugv.config import EnvConfig
from fireugv.env import map_paths
from fireugv.evaluate import evaluate, wilson


def least_steps(cfg: EnvConfig, fire_intensity: float) -> float:
    """[steps] to put out a fire of ``fire_intensity`` under full spray (sustained drop included)."""
    f, dt = cfg.sim.fire, cfg.sim.physics.control_dt
    net = f.suppression_rate - f.growth_rate * 0.25  # growth is at most g/4 (logistic)
    return math.ceil(max(fire_intensity - f.extinguish_threshold, 0.0) / net / dt) + f.sustain_steps


def path_lengths(maps: str, episodes: int, cfg: EnvConfig) -> list[dict]:
    """Per episode of the balanced protocol: map, path length [m] from the spawn to the nearest
    fire's edge round the static building, and the least steps to reach and put out every fire
    one after another in that order (a lower bound)."""
    import gymnasium as gym

    import fireugv  # noqa: F401
    from fireugv.geodesic import GeodesicDistance

    env = gym.make("FireUGV-v0", maps=maps, config=cfg)
    u = env.unwrapped
    names = [s.name for s in u.specs]
    fields: dict[str, GeodesicDistance] = {}
    speed = cfg.sim.robot.max_speed * cfg.sim.physics.control_dt  # [m/step]
    out = []
    for i in range(episodes):
        env.reset(seed=i, options={"map": names[i % len(names)]})
        w, truth = u.world, u.truth
        if w.spec.name not in fields:
            fields[w.spec.name] = GeodesicDistance(
                w.static_occupancy(), w.spec.grid, cfg.sim.robot.radius
            )
        g = fields[w.spec.name]
        f = truth.fires
        g.reset(f.position)
        p = truth.robot_pose
        d = np.array([g.distance(p.x, p.y, x, y) for x, y in f.position]) - f.radius
        reach = np.maximum(
            d - cfg.sim.robot.radius - 0.5, 0.0
        )  # the nearest fire within spray reach
        steps = reach.min() / speed + sum(least_steps(cfg, v) for v in f.intensity)
        out.append(
            {"seed": i, "map": w.spec.name, "path_m": float(d.min()), "least_steps": float(steps)}
        )
    env.close()
    return out


def summary(episodes: list[dict], paths: list[dict], limit: int) -> dict:
    n = len(episodes)
    nav = sum(e["nav_success"] for e in episodes)
    ext = sum(e["ext_success"] for e in episodes)
    tte = [e["tte_s"] for e in episodes if e["tte_s"] is not None]
    by_seed = {p["seed"]: p for p in paths}
    misses = [e for e in episodes if not e["ext_success"]]
    unavoidable = sum(by_seed[e["seed"]]["least_steps"] > limit for e in misses)
    lengths = np.array([p["path_m"] for p in paths]) if paths else np.zeros(0)
    return {
        "episodes": n, "nav_success": nav / n, "nav_success_ci": wilson(nav, n),
        "ext_success": ext / n, "ext_success_ci": wilson(ext, n),
        "tte_mean": float(np.mean(tte)) if tte else None,
        "misses": len(misses), "unavoidable_misses": int(unavoidable),
        "miss_stages": {e["failure"]: sum(m["failure"] == e["failure"] for m in misses) for e in misses},
        "path_m_median": float(np.median(lengths)) if len(lengths) else None,
        "path_m_p90": float(np.percentile(lengths, 90)) if len(lengths) else None,
    }  # fmt: skip


def run(sets=("train", "val", "test"), episodes=(50, 30, 50), out="results/task_ceiling", workers=2,
        max_steps=500, progress=True) -> dict:  # fmt: skip
    """The ceiling on each set; writes ``out`` (see the module docstring) and returns ceiling.json's dict."""
    out = Path(out)
    cfg = EnvConfig(max_steps=max_steps)
    report: dict = {"meta": {"policy": "oracle", "max_steps": max_steps, "protocol": "balanced"}}
    for name, n in zip(sets, episodes):
        maps = name if Path(name).exists() else f"maps/{name}"
        map_paths(maps)  # a clear error for a missing set
        res = evaluate(["oracle"], maps, n, 0, out / Path(maps).name, workers=workers, config=cfg,
                       progress=progress)  # fmt: skip
        eps = json.loads((out / Path(maps).name / "episodes.json").read_text())
        paths = path_lengths(maps, n, cfg)
        entry = summary(eps, paths, max_steps) | {"maps": maps, "oracle": res["oracle"]["failures"]}
        entry["per_map"] = {
            m: summary(
                [e for e in eps if e["map"] == m], [p for p in paths if p["map"] == m], max_steps
            )
            for m in sorted({e["map"] for e in eps})
        }
        report[Path(maps).name] = entry
    (out / "ceiling.json").write_text(json.dumps(report, indent=2))
    (out / "README.md").write_text(markdown(report, sets))
    return report


def markdown(report: dict, sets) -> str:
    def pct(v, ci):
        return f"{100 * v:.0f} % [{100 * ci[0]:.0f}, {100 * ci[1]:.0f}]"

    lines = ["# The task's ceiling: the oracle policy", "",
             "Written by `python experiments/task_ceiling.py` (module docstring: what the oracle knows, "
             "and what counts as an unavoidable miss). Balanced protocol: episode i on map i mod n, "
             f"seed i; {report['meta']['max_steps']} steps.", "",
             "| set / map | episodes | navigation | extinguishing | TTE s (successes) | misses (unavoidable) "
             "| path to fire m, median / 90th pct |", "|---|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for name in sets:
        key = Path(name).name
        r = report[key]
        rows = [(f"**{key}**", r)] + [(f"{key} / {m}", v) for m, v in r["per_map"].items()]
        for label, v in rows:
            tte = f"{v['tte_mean']:.1f}" if v["tte_mean"] is not None else "—"
            lines.append(f"| {label} | {v['episodes']} | {pct(v['nav_success'], v['nav_success_ci'])} | "
                         f"{pct(v['ext_success'], v['ext_success_ci'])} | {tte} | {v['misses']} "
                         f"({v['unavoidable_misses']}) | {v['path_m_median']:.1f} / {v['path_m_p90']:.1f} |")  # fmt: skip
    lines += ["", "Oracle misses by stage (`fireugv.failures`):", ""]
    for name in sets:
        r = report[Path(name).name]
        lines.append(
            f"- {Path(name).name}: "
            + (", ".join(f"{k}: {v}" for k, v in r["oracle"].items() if v) or "none")
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(
        description="The task's ceiling: the oracle policy on each map set."
    )
    ap.add_argument("--sets", nargs="+", default=["train", "val", "test"])
    ap.add_argument("--episodes", nargs="+", type=int, default=[50, 30, 50])
    ap.add_argument("--out", default="results/task_ceiling")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    if len(args.episodes) != len(args.sets):
        raise SystemExit("--episodes: one count per --sets entry")
    report = run(args.sets, args.episodes, args.out, args.workers)
    for name in args.sets:
        r = report[Path(name).name]
        print(f"{name}: navigation {100 * r['nav_success']:.0f} %, extinguishing {100 * r['ext_success']:.0f} % "
              f"({r['unavoidable_misses']} of {r['misses']} misses unavoidable)")  # fmt: skip
    print(f"wrote {args.out}/README.md, ceiling.json")


if __name__ == "__main__":
    main()
