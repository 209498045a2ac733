"""SLAM against ground truth: trajectory error, map agreement and time per scan, on one core.

    python benchmarks/bench_slam.py [--part short|loops|all] [--maps maps/test] [--steps 500]
                                    [--loop-maps A.yaml B.yaml] [--laps 3] [--noise 4]
                                    [--json results/bench_slam.json] [--md results/bench_slam.md]

``short``: a scripted LiDAR-only drive (``fireugv.demo.ScriptedDriver``, doors and carts moving as
each map says) in every map; on the same scans and wheel-odometry readings, each pose estimator
(kiss-icp, kiss-icp with the loop-closing pose graph, wheel odometry alone, and the ground-truth
pose: the labelled oracle) feeds its own occupancy grid (drawn again from the corrected poses when
a loop closes). ATE is the RMSE of position in the start-anchored frame (the start is the only
alignment) over the poses as the estimator gave them, scan by scan; RPE is per step; the grid is
compared with ``World.true_occupancy()`` at the last step (``fireugv.mapping.metrics``).

``loops``: laps of the bare loop corridors in ``maps/examples`` (``mapgen.loop_building``), the
wheels ``--noise`` times noisier than the simulator's, fires removed. Per estimator: the ATE of the
final (corrected) trajectory and of the poses as given online, and the relation error (Kümmerle et
al. 2009: mean and std of the translational and rotational error of the relative motion between
two scans) over short relations (5-10 s apart) and long ones (at least 0.9 of a lap apart): loop
closure must cut the long ones.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import platform
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import fireugv
from fireugv.config import MappingConfig, SimConfig, dotted_overrides, override
from fireugv.demo import ScriptedDriver
from fireugv.geometry import Pose2, relative_pose, wrap_angle
from fireugv.mapping.estimators import (
    ESTIMATORS,
    draw_scan,
    final_trajectory,
    loop_stats,
    make_pose_estimator,
)
from fireugv.mapping.metrics import (
    ate_rmse,
    map_agreement,
    relation_error,
    relation_pairs,
    rpe_rmse,
    true_occupancy_on,
)
from fireugv.mapping.noise import GENERIC_WHEELS, fit_wheel_noise, prior_of
from fireugv.mapping.occupancy import OccupancyGrid
from fireugv.runmeta import git_commit
from fireugv.sim.mapfile import load_map
from fireugv.sim.mapgen import loop_waypoints
from fireugv.sim.sensors import Lidar2D, WheelOdometry
from fireugv.sim.world import World
from fireugv.types import Action

ROOT = Path(__file__).resolve().parents[1]
MODES = ("kiss_icp", "pose_graph", "point_to_line", "wheel_odometry", "ground_truth")
VARIANTS = {"pose_graph_p2l": {"pose": "pose_graph", "graph": {"front_end": "point_to_line"}}}
"""estimators named beyond ``mapping.pose``'s own names: the pose graph on the point-to-line front-end"""
LOOP_MODES = ("pose_graph_p2l", "point_to_line", "pose_graph", "kiss_icp", "wheel_odometry")
LOOP_MAPS = (ROOT / "maps" / "examples" / "ros_loop_20x14.yaml",
             ROOT / "maps" / "examples" / "ros_loop_50x30.yaml")  # fmt: skip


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
            revision = estimators[m].revision
            pose = estimators[m].update(scan, reading, pose_true)
            t1 = time.perf_counter()
            draw_scan(grids[m], estimators[m], scan, pose, revision)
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


class LapDriver:
    """Drives laps of a loop's centre line on the true pose (a benchmark's script, never an
    estimator's input): pure pursuit of a point ``lookahead`` [m] ahead on the line, turning
    while the heading is off by more than half a turn step."""

    def __init__(self, corners: np.ndarray, lookahead: float = 1.5, spacing: float = 0.25,
                 aim: float = 0.16):  # fmt: skip
        legs = [np.linspace(a, b, max(2, int(np.hypot(*(b - a)) / spacing)), endpoint=False)
                for a, b in zip(corners, np.roll(corners, -1, axis=0))]  # fmt: skip
        self.line = np.concatenate(legs)
        self.ahead = max(1, int(round(lookahead / spacing)))
        self.aim = aim
        self.passed = 0  # line points passed since the start

    @property
    def laps(self) -> float:
        return self.passed / len(self.line)

    def act(self, pose) -> int:
        n = len(self.line)
        near = self.passed + np.arange(-2, 2 * self.ahead)
        d = np.hypot(*(self.line[near % n] - (pose.x, pose.y)).T)
        self.passed = max(self.passed, int(near[np.argmin(d)]))
        goal = self.line[(self.passed + self.ahead) % n]
        err = wrap_angle(math.atan2(goal[1] - pose.y, goal[0] - pose.x) - pose.yaw)
        if abs(err) > self.aim:
            return int(Action.TURN_LEFT if err > 0 else Action.TURN_RIGHT)
        return int(Action.FORWARD)


@dataclass
class LapRecord:
    """A recorded lap drive: per scan its stamp, scan, wheel reading and true start-anchored pose."""

    name: str
    laps: float
    noise: float
    stamps: np.ndarray
    scans: list
    readings: list
    truth: np.ndarray


def record_laps(map_path, laps: float, noise: float, seed: int = 0, lidar: dict | None = None):
    """``laps`` laps of a ``loop_building`` map (its size in its name), the wheels ``noise`` times
    noisier than the simulator's and ``lidar`` overriding ``LidarConfig`` fields; fires removed."""
    spec = load_map(map_path)
    width, height = (float(v) for v in spec.name.split("_")[-1].split("x"))
    corners = loop_waypoints(width, height)
    base = SimConfig()
    o = base.odometry
    odometry = dataclasses.replace(
        o, trans_noise=o.trans_noise * noise, rot_noise=o.rot_noise * noise,
        rot_per_trans_noise=o.rot_per_trans_noise * noise, scale_bias_std=o.scale_bias_std * noise)  # fmt: skip
    sim = dataclasses.replace(base, odometry=odometry,
                              lidar=override(base.lidar, lidar or {}, "lidar"))  # fmt: skip
    world = World(spec, sim)
    sensor, wheels = Lidar2D(sim.lidar), WheelOdometry(sim.odometry)
    world.reset(seed=seed)
    world.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))  # a bare building: nothing burns
    start = Pose2(float(corners[0, 0]), float(corners[0, 1]), 0.0)
    world.place_robot(start)
    sensor.reset(world)
    wheels.reset(world)
    driver = LapDriver(corners)
    scans, readings, truth = [], [], []
    scan, reading = sensor.read(world), wheels.read(world)
    for _ in range(int(laps * len(driver.line) * 4)):  # a lap takes ~1.3 steps a line point
        if driver.laps >= laps:
            break
        pose_true = world.robot.pose
        scans.append(scan)
        readings.append(reading)
        truth.append(start.between(pose_true).as_array())
        world.step(driver.act(pose_true))
        scan, reading = sensor.read(world), wheels.read(world)
    world.close()
    stamps = np.arange(len(scans)) * sim.physics.control_dt
    return LapRecord(spec.name, laps, noise, stamps, scans, readings, np.array(truth))


def score(rec: LapRecord, estimator) -> dict:
    """Run ``estimator`` over the recorded drive: ATE of its final and online poses, relation error
    over short (5-10 s) and long (>= 0.9 lap) spans, its loop counts and time per scan."""
    online, secs = [], 0.0
    for scan, reading in zip(rec.scans, rec.readings):
        t0 = time.perf_counter()
        online.append(estimator.update(scan, reading).as_array())
        secs += time.perf_counter() - t0
    online = np.array(online)
    traj = final_trajectory(estimator, online)
    lap_s = len(rec.stamps) * (rec.stamps[1] - rec.stamps[0]) / rec.laps
    spans = {"short": relation_pairs(rec.stamps, 5.0, 10.0, every=10),
             "long": relation_pairs(rec.stamps, 0.9 * lap_s, every=10)}  # fmt: skip
    row = {"label": estimator.label, "ate_m": ate_rmse(traj, rec.truth),
           "online_ate_m": ate_rmse(online, rec.truth), "ms_per_scan": 1e3 * secs / len(online)}  # fmt: skip
    for name, pairs in spans.items():
        rel = relative_pose(rec.truth[pairs[:, 0]], rec.truth[pairs[:, 1]])
        err = relation_error(rec.stamps, traj, rec.stamps[pairs], rel)
        row.update({f"{name}_{k}": v for k, v in err.items()})
    return row | loop_stats(estimator)


def _summary(rec: LapRecord, rows: dict) -> dict:
    travelled = float(np.sum(np.hypot(*np.diff(rec.truth[:, :2], axis=0).T)))
    return {"map": rec.name, "laps": rec.laps, "noise": rec.noise, "scans": len(rec.scans),
            "distance_m": travelled, "modes": rows}  # fmt: skip


def estimator_for(mode: str, cfg: MappingConfig):
    """The estimator ``mode`` names (``mapping.pose`` or a ``VARIANTS`` key) on ``cfg``."""
    return make_pose_estimator(override(cfg, VARIANTS.get(mode, {"pose": mode}), "mode"))


def lap_drive(map_path, laps: float, noise: float, cfg: MappingConfig, seed: int = 0,
              modes=LOOP_MODES) -> dict:  # fmt: skip
    """``record_laps``, then ``score`` for each estimator in ``modes`` on ``cfg``."""
    rec = record_laps(map_path, laps, noise, seed)
    return _summary(rec, {m: score(rec, estimator_for(m, cfg)) for m in modes})


PRIOR_LIDAR = {"fov": math.pi, "beams": 181, "max_range": 30.0, "noise_std": 0.02}
"""the ``prior`` part's laser: 181 beams over 180 degrees to 30 m, 2 cm noise (a SICK LMS-like
scanner, as on the robots of the public 2D SLAM logs)"""


def run_prior(map_path=LOOP_MAPS[1], laps: float = 2, noise: float = 4.0, seed: int = 0,
              pin: bool = True, mapping: dict | None = None) -> dict:  # fmt: skip
    """The wheel-odometry prior: laps with a 180-degree laser and wheels ``noise`` times the
    simulator's, each estimator with the simulator's prior (``MappingConfig``'s defaults),
    ``GENERIC_WHEELS`` (``fireugv slam``'s default) and the prior fitted from the same drive."""
    if pin and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    rec = record_laps(map_path, laps, noise, seed, PRIOR_LIDAR)
    base = override(MappingConfig(size=128.0, max_range=PRIOR_LIDAR["max_range"]), mapping or {},
                    "mapping")  # fmt: skip
    fitted = fit_wheel_noise(zip(rec.scans, rec.readings), base)
    priors = {"simulator": {}, "generic": GENERIC_WHEELS, "fitted": fitted["mapping"]}
    rows = {}
    for name, prior in priors.items():
        cfg = override(base, dict(prior), "prior")
        for m in ("kiss_icp", "pose_graph", "point_to_line", "pose_graph_p2l"):
            rows[f"{m}/{name}"] = {**score(rec, estimator_for(m, cfg)), "prior": name, **prior_of(cfg)}
    return {"part": "prior", "lidar": PRIOR_LIDAR, "fitted_steps": fitted["steps"],
            "seed": seed, "commit": git_commit(), **_summary(rec, rows)}  # fmt: skip


def table_prior(result: dict) -> str:
    lines = [
        f"{result['map']}, {result['laps']:g} laps, 181-beam 180-degree laser to 30 m, wheel noise "
        f"{result['noise']:g}x the simulator's; the wheel-odometry prior the estimator assumes",
        "",
        "| pose | prior | trans std /m | rot std /rad | rot std /m | ATE m (final) | "
        "long relations m | short relations m |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for m in result["modes"].values():
        lines.append(
            f"| {m['label']} | {m['prior']} | {m['prior_trans_std']:.3f} | {m['prior_rot_std']:.3f} | "
            f"{m['prior_rot_per_m']:.3f} | {m['ate_m']:.3f} | {m['long_trans_mean_m']:.3f} ± "
            f"{m['long_trans_std_m']:.3f} | {m['short_trans_mean_m']:.3f} ± {m['short_trans_std_m']:.3f} |"
        )
    return "\n".join(lines)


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




def run_loops(maps=LOOP_MAPS, laps: float = 3, noise: float = 4.0, seed: int = 0, pin: bool = True,
              mapping: dict | None = None, modes: tuple = LOOP_MODES) -> dict:  # fmt: skip
    """``lap_drive`` on each of ``maps``; the grid size follows the largest map."""
    if pin and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    cfg = override(MappingConfig(size=128.0), mapping or {}, "mapping")
    per_map = {}
    for path in maps:
        row = lap_drive(path, laps, noise, cfg, seed, modes)
        per_map[row["map"]] = row
    return {"part": "loops", "laps": laps, "noise": noise, "seed": seed,
            "cores": 1 if pin else os.cpu_count(), "fireugv": fireugv.__version__,
            "commit": git_commit(), "mapping": dataclasses.asdict(cfg), "per_map": per_map}  # fmt: skip


def table_loops(result: dict) -> str:
    lines = [
        f"laps of the bare loop corridors in maps/examples, {result['laps']:g} laps, wheel noise "
        f"{result['noise']:g}x the simulator's (seed {result['seed']}, {result['cores']} core)",
        "",
        "| map | pose | scans | distance m | ATE m (final) | ATE m (online) | short relations m "
        "| short deg | long relations m | long deg | loops verified / accepted / rejected / gated "
        "| ms per scan |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, r in result["per_map"].items():
        for m in r["modes"].values():
            loops = (f"{m['loops_found']} / {m['loops_accepted']} / {m['loops_rejected']} / "
                     f"{m['loops_gated']}" if "loops_found" in m else "-")  # fmt: skip
            lines.append(
                f"| {name} | {m['label']} | {r['scans']} | {r['distance_m']:.0f} | {m['ate_m']:.3f} | "
                f"{m['online_ate_m']:.3f} | {m['short_trans_mean_m']:.3f} ± {m['short_trans_std_m']:.3f} | "
                f"{m['short_rot_mean_deg']:.2f} ± {m['short_rot_std_deg']:.2f} | "
                f"{m['long_trans_mean_m']:.3f} ± {m['long_trans_std_m']:.3f} | "
                f"{m['long_rot_mean_deg']:.2f} ± {m['long_rot_std_deg']:.2f} | {loops} | "
                f"{m['ms_per_scan']:.2f} |"
            )
    lines += ["", "loops: verified = candidates ICP checked; rejected = passed ICP, failed the graph's "
              "chi-square test; gated = Scan Context look-alikes the graph's uncertainty ruled out "
              "before ICP. Relations: short 5-10 s apart, long at least 0.9 lap apart; final = "
              "the trajectory after the last optimisation, online = the poses as given scan by scan",
              ""]  # fmt: skip
    for name, r in result["per_map"].items():
        rows = r["modes"]
        for graph, front in (("pose_graph", "kiss_icp"), ("pose_graph_p2l", "point_to_line")):
            if graph in rows and front in rows:
                alone, closed = rows[front]["long_trans_mean_m"], rows[graph]["long_trans_mean_m"]
                lines.append(f"- {name}: loop closure cuts the long-relation error of "
                             f"{rows[front]['label']} {alone / max(closed, 1e-9):.1f}x ({alone:.3f} m "
                             f"alone, {closed:.3f} m with the pose graph)")  # fmt: skip
    return "\n".join(lines)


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
    ap.add_argument("--part", choices=["short", "loops", "prior", "all"], default="all")
    ap.add_argument(
        "--maps", default=str(ROOT / "maps" / "test"), help="short: folder of maps or one map YAML"
    )
    ap.add_argument("--steps", type=int, default=500, help="short: steps per drive")
    ap.add_argument("--loop-maps", nargs="+", type=Path, default=list(LOOP_MAPS),
                    help="loops: loop_building maps (their size in their name)")  # fmt: skip
    ap.add_argument("--laps", type=float, default=3, help="loops: laps per map")
    ap.add_argument("--noise", type=float, default=4.0,
                    help="loops: wheel-odometry noise, times the simulator's")  # fmt: skip
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, help="also write the numbers here")
    ap.add_argument("--md", type=Path, help="also write the table here")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="override a MappingConfig field, e.g. --set voxel_size=0.3 or "
                         "--set graph.min_fitness=0.8 (repeatable)")  # fmt: skip
    ap.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    args = ap.parse_args(argv)
    mapping = dotted_overrides(args.set)
    result, texts = {}, []
    if args.part in ("short", "all"):
        result["short"] = run(
            args.maps, args.steps, args.seed, pin=not args.all_cores, mapping=mapping
        )
        texts.append(table(result["short"]))
    if args.part in ("loops", "all"):
        result["loops"] = run_loops(args.loop_maps, args.laps, args.noise, args.seed,
                                    pin=not args.all_cores, mapping=mapping)  # fmt: skip
        texts.append(table_loops(result["loops"]))
    if args.part in ("prior", "all"):
        result["prior"] = run_prior(seed=args.seed, pin=not args.all_cores, mapping=mapping)
        texts.append(table_prior(result["prior"]))
    text = "\n\n".join(texts)
    print(text)
    for path, body in ((args.json, json.dumps(result, indent=2)), (args.md, text + "\n")):
        if path:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(body)


if __name__ == "__main__":
    main()
