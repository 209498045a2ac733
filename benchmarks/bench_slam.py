"""SLAM against ground truth: trajectory error, map agreement and time per scan, on one core.

    python benchmarks/bench_slam.py [--maps maps/test] [--steps 500] [--seed 0]
                                    [--json results/bench_slam.json] [--md results/bench_slam.md]

A scripted LiDAR-only drive (``fireugv.demo.ScriptedDriver``, doors and carts moving as each map
says) in every map; on the same scans and wheel-odometry readings, each pose estimator (kiss-icp, wheel
odometry alone, and the ground-truth pose: the labelled oracle) feeds its own occupancy grid. ATE is
the RMSE of position in the start-anchored frame (the start is the only alignment); RPE is per step;
the grid is compared with ``World.true_occupancy()`` at the last step (``fireugv.mapping.metrics``).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import platform
import time
from pathlib import Path

import numpy as np
import yaml

import fireugv
from fireugv.config import MappingConfig, SimConfig, override
from fireugv.demo import ScriptedDriver
from fireugv.geometry import wrap_angle
from fireugv.mapping.metrics import ate_rmse, map_agreement, rpe_rmse, true_occupancy_on
from fireugv.mapping.occupancy import OccupancyGrid
from fireugv.mapping.odometry import ESTIMATORS
from fireugv.runmeta import git_commit
from fireugv.sim.mapfile import load_map
from fireugv.sim.sensors import Lidar2D, WheelOdometry
from fireugv.sim.world import World

ROOT = Path(__file__).resolve().parents[1]
MODES = ("kiss_icp", "wheel_odometry", "ground_truth")


def drive(spec, sim: SimConfig, cfg: MappingConfig, steps: int, seed: int, modes=MODES) -> dict:
    """One scripted drive in ``spec``; returns a row per pose estimator in ``modes``."""
    world = World(spec, sim)
    lidar, wheels = Lidar2D(sim.lidar), WheelOdometry(sim.odometry)
    truth = world.reset(seed=seed)
    lidar.reset(world)
    wheels.reset(world)
    start = truth.robot_pose
    driver = ScriptedDriver(np.random.default_rng(seed))
    estimators = {m: ESTIMATORS[m](cfg) for m in modes}
    grids = {m: OccupancyGrid(cfg) for m in modes}
    path = {m: [] for m in modes}
    secs = {m: [0.0, 0.0] for m in modes}  # odometry, grid update
    path_true, collisions = [], 0
    scan, reading = lidar.read(world), wheels.read(world)  # the reading at reset: no motion yet
    for k in range(steps + 1):
        pose_true = world.robot.pose
        path_true.append(start.between(pose_true).as_array())
        for m in modes:
            t0 = time.perf_counter()
            pose = estimators[m].update(scan, reading, pose_true)
            t1 = time.perf_counter()
            grids[m].update(scan, pose)
            t2 = time.perf_counter()
            secs[m][0] += t1 - t0
            secs[m][1] += t2 - t1
            path[m].append(pose.as_array())
        if k == steps:
            break
        truth = world.step(driver.act(scan, None))
        collisions += truth.collided
        scan, reading = lidar.read(world), wheels.read(world)
    truth_grid = true_occupancy_on(grids[modes[0]].spec, start, world.true_occupancy(), spec.grid)
    true_path = np.array(path_true)
    travelled = float(np.sum(np.hypot(*np.diff(true_path[:, :2], axis=0).T)))
    rows = {}
    for m in modes:
        est = np.array(path[m])
        rpe_t, rpe_r = rpe_rmse(est, true_path)
        g = grids[m]
        rows[m] = {
            "label": estimators[m].label,
            "ate_m": ate_rmse(est, true_path),
            "final_error_m": float(np.hypot(*(est[-1, :2] - true_path[-1, :2]))),
            "final_yaw_error_deg": math.degrees(abs(wrap_angle(est[-1, 2] - true_path[-1, 2]))),
            "rpe_trans_m": rpe_t,
            "rpe_rot_deg": math.degrees(rpe_r),
            **map_agreement(g.occupied(), g.known(), truth_grid),
            "odometry_ms": 1e3 * secs[m][0] / (steps + 1),
            "grid_ms": 1e3 * secs[m][1] / (steps + 1),
            "fallbacks": getattr(estimators[m], "fallbacks", 0),
        }  # fmt: skip
    world.close()
    return {"distance_m": travelled, "collisions": int(collisions), "modes": rows}


def run(
    maps: str | Path = ROOT / "maps" / "test",
    steps: int = 500,
    seed: int = 0,
    pin: bool = True,
    mapping: dict | None = None,
    modes: tuple = MODES,
) -> dict:
    """Drive every map in ``maps`` (a folder or one YAML); ``mapping`` overrides ``MappingConfig``
    fields. Returns rows per map and estimator, and their means."""
    if pin and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    paths = sorted(Path(maps).glob("*.yaml")) if Path(maps).is_dir() else [Path(maps)]
    if not paths:
        raise FileNotFoundError(f"{maps}: no map files")
    sim = SimConfig()
    cfg = override(MappingConfig(), mapping or {}, "mapping")
    per_map = {}
    for path in paths:
        spec = load_map(path, sim.robot.radius)
        per_map[spec.name] = drive(spec, sim, cfg, steps, seed, modes)
    first = next(iter(per_map.values()))["modes"]
    mean = {
        m: {k: (v if isinstance(v, str) else float(np.mean([r["modes"][m][k] for r in per_map.values()])))
            for k, v in first[m].items()}
        for m in modes
    }  # fmt: skip
    return {
        "maps": _relative(maps), "steps": steps, "seed": seed, "cores": 1 if pin else os.cpu_count(),
        "fireugv": fireugv.__version__, "commit": git_commit(),
        "cpu": platform.processor() or platform.machine(), "mapping": dataclasses.asdict(cfg),
        "lidar_beams": sim.lidar.beams, "per_map": per_map, "mean": mean,
    }  # fmt: skip


def _relative(path) -> str:
    path = Path(path).resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def table(result: dict) -> str:
    c = result["mapping"]
    lines = [
        f"maps: {result['maps']}, {result['steps']}-step scripted drives (seed {result['seed']}), "
        f"{result['cores']} core; LiDAR {result['lidar_beams']} beams; grid cell {c['cell']} m, "
        f"kiss-icp voxel {c['voxel_size']} m",
        "",
        "| map | pose | ATE m | RPE cm/step | RPE deg/step | occupied IoU | precision | recall "
        "| known-cell accuracy | odometry ms | grid ms |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    rows = [(name, r["modes"]) for name, r in result["per_map"].items()] + [
        ("**mean**", result["mean"])
    ]
    for name, modes in rows:
        for m in modes.values():
            lines.append(
                f"| {name} | {m['label']} | {m['ate_m']:.3f} | {100 * m['rpe_trans_m']:.2f} | "
                f"{m['rpe_rot_deg']:.2f} | {m['iou']:.3f} | {m['precision']:.3f} | {m['recall']:.3f} | "
                f"{m['accuracy']:.3f} | {m['odometry_ms']:.2f} | {m['grid_ms']:.2f} |"
            )
    dist = np.mean([r["distance_m"] for r in result["per_map"].values()])
    lines += ["", f"mean distance driven: {dist:.1f} m; ground-truth pose rows are the oracle "
              "ablation (no SLAM error), not a result of the estimator"]  # fmt: skip
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--maps", default=str(ROOT / "maps" / "test"), help="folder of maps or one map YAML"
    )
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, help="also write the numbers here")
    ap.add_argument("--md", type=Path, help="also write the table here")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="override a MappingConfig field, e.g. --set voxel_size=0.3 (repeatable)")  # fmt: skip
    ap.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    args = ap.parse_args(argv)
    mapping = {}
    for item in args.set:
        key, _, value = item.partition("=")
        mapping[key] = yaml.safe_load(value)
    result = run(args.maps, args.steps, args.seed, pin=not args.all_cores, mapping=mapping)
    text = table(result)
    print(text)
    for path, body in ((args.json, json.dumps(result, indent=2)), (args.md, text + "\n")):
        if path:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(body)


if __name__ == "__main__":
    main()
