"""The heat grid with a camera frame every step and every other step, on the same trajectories.

    python experiments/camera_period.py [--sets train val] [--episodes 20 12] [--periods 1 2] \
        [--max-steps 500] [--out results/camera_period]

``EnvConfig.camera_period`` sets how often the RGB and thermal cameras render and the heat grid
updates (the LiDAR, SLAM and occupancy grid run every step). Rendering is a third of an env step,
so training at period 2 is faster; this measures what it costs the heat grid. The A* searcher drives
each episode at the first period (balanced protocol: episode i on map i mod n, seed i); its action
sequence is then replayed at the other periods. The world does not depend on sensing, so every
period sees the same trajectory, fires and doors, and only the heat belief differs. Per period:

- fires detected: the share of the episodes' fires whose disc (+0.3 m) reached the detection
  threshold in the heat grid at some step (``fireugv.failures``' detection), with 95 % intervals;
- detection delay: mean steps from a fire's first detection at the first period to its detection at
  this one (over the fires both detect; 0 at the first period);
- false heat: mean area [m^2] over the steps of heat-grid cells at the threshold farther than 1 m
  from every burning fire (hot objects taken for fires, smears);
- observation difference: mean absolute difference [0-255] of the agent's heat channel from the
  first period's, over the steps.

Writes ``--out/camera_period.json`` and ``--out/README.md``. maps/train and maps/val only.
"""

from __future__ import annotations

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FALSE_HEAT_M = 1.0  # [m] heat this far from every burning fire is false heat


def run_episode(job: dict) -> dict:
    """One episode: A* at ``periods[0]``, its actions replayed at the others; per-period metrics."""
    import dataclasses

    import gymnasium as gym

    import fireugv  # noqa: F401
    from fireugv.config import EnvConfig
    from fireugv.evaluate import make_policy
    from fireugv.failures import DETECT_U8, EpisodeWitness
    from fireugv.oracle import belief_of, world_to_map

    out, actions, first_obs = {}, None, None
    for period in job["periods"]:
        cfg = dataclasses.replace(EnvConfig(), camera_period=period, max_steps=job["max_steps"])
        env = gym.make("FireUGV-v0", maps=job["maps"], config=cfg)
        u = env.unwrapped
        names = [s.name for s in u.specs]
        obs, _ = env.reset(seed=job["seed"], options={"map": names[job["episode"] % len(names)]})
        policy = make_policy("astar", job["seed"]) if actions is None else None
        if policy is not None:
            policy.reset()
        belief = belief_of("sensors")
        witness = EpisodeWitness(cfg.sim.robot.radius)
        taken, heats, false_area, diffs = [], [], [], []
        step = 0
        while True:
            b = belief(env)
            to_map = world_to_map(env)
            witness.update(u.truth, b, to_map)
            f = u.truth.fires
            hot = b.heat >= DETECT_U8
            if hot.any():
                rr, cc = np.nonzero(hot)
                xy = b.spec.cell_to_world(np.stack([rr, cc], axis=1))
                far = np.ones(len(xy), dtype=bool)
                for (x, y), r, burning in zip(to_map.transform(f.position), f.radius, f.burning):
                    if burning:
                        far &= np.hypot(xy[:, 0] - x, xy[:, 1] - y) > r + FALSE_HEAT_M
                false_area.append(float(far.sum()) * b.spec.resolution**2)
            else:
                false_area.append(0.0)
            heats.append(obs["heat"].copy())
            a = policy.act(obs, b) if policy is not None else actions[step]
            taken.append(int(a))
            obs, _, term, trunc, _ = env.step(a)
            step += 1
            if term or trunc or (actions is not None and step >= len(actions)):
                break
        env.close()
        if actions is None:
            actions, first_obs = taken, heats
        else:
            n = min(len(first_obs), len(heats))
            diffs = [
                float(np.abs(first_obs[i].astype(np.int16) - heats[i]).mean()) for i in range(n)
            ]
        out[str(period)] = {"detected": witness.detected.tolist(), "false_area_m2": float(np.mean(false_area)),
                            "obs_diff": float(np.mean(diffs)) if diffs else 0.0}  # fmt: skip
    return {"set": job["set"], "seed": job["seed"], "map": names[job["episode"] % len(names)],
            "steps": len(actions), "periods": out}  # fmt: skip


def summarize(episodes: list[dict], periods: list[int]) -> dict:
    from fireugv.evaluate import wilson

    first = str(periods[0])
    res = {}
    for p in map(str, periods):
        det = [d >= 0 for e in episodes for d in e["periods"][p]["detected"]]
        delay = [d2 - d1 for e in episodes
                 for d1, d2 in zip(e["periods"][first]["detected"], e["periods"][p]["detected"])
                 if d1 >= 0 and d2 >= 0]  # fmt: skip
        k, n = int(sum(det)), len(det)
        res[p] = {"fires": n, "detected": k, "detected_rate": k / n if n else math.nan,
                  "detected_ci95": wilson(k, n), "delay_steps": float(np.mean(delay)) if delay else math.nan,
                  "false_area_m2": float(np.mean([e["periods"][p]["false_area_m2"] for e in episodes])),
                  "obs_diff": float(np.mean([e["periods"][p]["obs_diff"] for e in episodes]))}  # fmt: skip
    return res


def table(summary: dict, sets: dict, periods: list[int]) -> str:
    lines = ["# The heat grid at camera period 1 and 2", "",
             "Written by `python experiments/camera_period.py` (A* drives at period "
             f"{periods[0]}; the same actions replayed at the others; see the script's docstring).", ""]  # fmt: skip
    for name, n in sets.items():
        lines += [f"## maps/{name}: {n} episodes", "",
                  "| camera period | fires detected | detection delay (steps) | false heat (m^2) | heat channel difference (0-255) |",
                  "|---:|---:|---:|---:|---:|"]  # fmt: skip
        for p, r in summary[name].items():
            lo, hi = r["detected_ci95"]
            lines.append(f"| {p} | {r['detected']}/{r['fires']} ({100 * r['detected_rate']:.1f} % "
                         f"[{100 * lo:.0f}, {100 * hi:.0f}]) | {r['delay_steps']:.2f} | "
                         f"{r['false_area_m2']:.3f} | {r['obs_diff']:.2f} |")  # fmt: skip
        lines.append("")
    return "\n".join(lines)


def run(sets=("train", "val"), episodes=(20, 12), periods=(1, 2), out=ROOT / "results" / "camera_period",
        workers: int = 2, max_steps: int = 500) -> dict:  # fmt: skip
    """Every episode at every period; writes ``out``'s JSON and README; returns the summary."""
    if "test" in sets:
        raise SystemExit("maps/train and maps/val only: maps/test is for final results")
    periods = list(periods)
    jobs = [{"set": s, "maps": str(ROOT / "maps" / s), "seed": i, "episode": i, "periods": periods,
             "max_steps": max_steps} for s, n in zip(sets, episodes) for i in range(n)]  # fmt: skip
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            eps = list(pool.map(run_episode, jobs))
    else:
        eps = [run_episode(j) for j in jobs]
    counts = dict(zip(sets, episodes))
    summary = {s: summarize([e for e in eps if e["set"] == s], periods) for s in counts}
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "camera_period.json").write_text(
        json.dumps({"summary": summary, "episodes": eps}, indent=1)
    )
    text = table(summary, counts, periods)
    (out / "README.md").write_text(text + "\n")
    print(text)
    return summary


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", nargs="+", default=["train", "val"])
    ap.add_argument("--episodes", nargs="+", type=int, default=[20, 12])
    ap.add_argument("--periods", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--max-steps", type=int, default=500, help="episode limit (the paper's 500)")
    ap.add_argument("--out", default=str(ROOT / "results" / "camera_period"))
    a = ap.parse_args()
    run(a.sets, a.episodes, a.periods, a.out, a.workers, a.max_steps)


if __name__ == "__main__":
    main()
