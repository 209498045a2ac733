"""A scripted drive with every sensor on: the pipeline without a policy.

A reactive driver that uses only raw sensors: it wanders with LiDAR obstacle avoidance, turns toward
the hottest thermal pixel over a threshold, drives up to it and sprays when the LiDAR says it is
within reach. It exercises the whole simulated building and every sensor in one episode.

With a CARMEN log path the drive is also logged as a SLAM data set would be: per scan, the scan, the
integrated wheel odometry read at the same instant and the true pose (start-anchored), and beside it
a relations file of the true motions (``fireugv.mapping.logs``, ``fireugv.mapping.metrics``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .config import SimConfig
from .geometry import Pose2
from .sim.mapfile import load_map
from .sim.sensors import Lidar2D, LidarScan, RgbdCamera, ThermalCamera, ThermalFrame, WheelOdometry
from .sim.world import World
from .types import Action

HOT_C = 100.0  # [degC] thermal pixels above this are taken for fire (radiators fool it: no fusion)
AIM_TOL = math.radians(12)  # [rad] the driver sprays or drives on when the heat is this close ahead
SPRAY_AT = 1.3  # [m] LiDAR range at which the driver sprays
BLOCKED_AT = 0.6  # [m] the driver turns away from anything this close in its swept path
ROBOT_HALF_WIDTH = 0.25  # [m]
RELATION_MIN_DT = 2.0  # [s] span of the relations written beside a drive's CARMEN log
RELATION_EVERY = 5  # [scans] a relation starts at every this many scans


@dataclass
class ScriptedDriver:
    """Wander, home in on heat, spray. ``act(scan, thermal)`` -> action."""

    rng: np.random.Generator
    turn_action: int = int(Action.TURN_LEFT)
    turn_steps: int = 0

    def act(self, scan: LidarScan, thermal: ThermalFrame | None) -> int:
        r = np.where(np.isfinite(scan.ranges_m), scan.ranges_m, scan.max_range)
        r = np.nan_to_num(r, nan=scan.max_range)
        a = scan.angles_rad

        def ahead(half):
            sel = np.abs(a) <= half
            return float(r[sel].min()) if sel.any() else scan.max_range

        if thermal is not None and thermal.temperature_c.max() > HOT_C:
            col = int(np.argmax(thermal.temperature_c.max(axis=0)))
            k = thermal.intrinsics
            bearing = -math.atan((col + 0.5 - k[0, 2]) / k[0, 0])
            if abs(bearing) > AIM_TOL:
                return int(Action.TURN_LEFT if bearing > 0 else Action.TURN_RIGHT)
            if ahead(AIM_TOL) <= SPRAY_AT:
                return int(Action.SPRAY)
            if ahead(math.radians(30)) > BLOCKED_AT:
                return int(Action.FORWARD)
        if self.turn_steps:
            self.turn_steps -= 1
            return self.turn_action
        fwd, side = r * np.cos(a), np.abs(r * np.sin(a))
        in_path = (fwd > 0) & (side < ROBOT_HALF_WIDTH + 0.08) & (fwd < BLOCKED_AT)
        if in_path.any():  # commit to a turn toward the more open side
            left = r[(a > 0.3) & (a < 1.5)].mean()
            right = r[(a < -0.3) & (a > -1.5)].mean()
            self.turn_action = int(Action.TURN_LEFT if left >= right else Action.TURN_RIGHT)
            self.turn_steps = int(self.rng.integers(2, 6))
            return self.turn_action
        if self.rng.random() < 0.03:
            self.turn_action = int(self.rng.choice([Action.TURN_LEFT, Action.TURN_RIGHT]))
            self.turn_steps = int(self.rng.integers(2, 8))
        return int(Action.FORWARD)


def write_drive_log(path: str | Path, stamps, scans, odometry, truth) -> dict:
    """Write a drive's CARMEN log at ``path`` (``write_carmen``) and, beside it with the suffix
    ``.relations``, the true motions over ``RELATION_MIN_DT`` from every ``RELATION_EVERY``-th scan
    (``relation_pairs`` on ``truth``). Returns their paths as ``{"carmen", "relations"}``."""
    from .mapping.logs import write_carmen
    from .mapping.metrics import relation_pairs, write_relations

    path = Path(path)
    relations = path.with_suffix(".relations")
    if relations == path:
        raise ValueError(f"{path}: a CARMEN log cannot have the relations file's suffix")
    path.parent.mkdir(parents=True, exist_ok=True)
    write_carmen(path, stamps, scans, odometry, truth)
    pairs = relation_pairs(stamps, RELATION_MIN_DT, every=RELATION_EVERY)
    write_relations(relations, stamps, truth, pairs)
    return {"carmen": str(path), "relations": str(relations)}


def run(
    map_path: str | Path,
    steps: int = 300,
    seed: int = 0,
    out: str | Path | None = None,
    progress=None,
    carmen: str | Path | None = None,
) -> dict:
    """Drive one episode; return its summary (and write PNGs into ``out``, and the drive's CARMEN
    log and relations file at ``carmen`` (``write_drive_log``), when given)."""
    cfg = SimConfig()
    spec = load_map(map_path, cfg.robot.radius)
    world = World(spec, cfg)
    lidar, camera = Lidar2D(cfg.lidar), RgbdCamera(cfg.camera)
    thermal, odom = ThermalCamera(cfg.thermal), WheelOdometry(cfg.odometry)
    truth = world.reset(seed=seed)
    for s in (lidar, camera, thermal, odom):
        s.reset(world)
    driver = ScriptedDriver(np.random.default_rng(seed))
    start = truth.robot_pose
    path_true, path_odom = [start.as_array()[:2]], [start.as_array()[:2]]
    collisions = extinguished = sprays = 0
    frame = shown = None  # the picture kept is the hottest view of the episode
    dt = cfg.physics.control_dt
    odom_pose = Pose2()  # the integrated wheel odometry at reset
    logged = {"stamps": [], "scans": [], "odometry": [], "truth": []}  # per scan, at its instant
    for _ in range(steps):
        scan, heat = lidar.read(world), thermal.read(world)
        logged["stamps"].append(world.step_count * dt)
        logged["scans"].append(scan)
        logged["odometry"].append(odom_pose.as_array())
        logged["truth"].append(start.between(world.robot.pose).as_array())
        if shown is None or heat.temperature_c.max() > shown.temperature_c.max() + 1.0:
            frame, shown = camera.read(world), heat
        truth = world.step(driver.act(scan, heat))
        reading = odom.read(world)
        odom_pose = reading.pose
        collisions += truth.collided
        extinguished += truth.extinguished
        sprays += truth.spraying
        path_true.append(truth.robot_pose.as_array()[:2])
        path_odom.append(start.compose(reading.pose).as_array()[:2])
        if progress is not None:
            progress.update(1)
        if truth.fires.n_burning == 0:
            break
    drift = float(np.hypot(*(path_true[-1] - path_odom[-1])))
    travelled = float(np.sum(np.hypot(*np.diff(np.array(path_true), axis=0).T)))
    summary = {
        "map": spec.name, "seed": seed, "steps": truth.step, "fires": len(truth.fires.radius),
        "extinguished": extinguished, "collisions": collisions, "spray_steps": sprays,
        "water_used_l": round(truth.water_used, 2), "distance_m": round(travelled, 2),
        "odometry_drift_m": round(drift, 3),
    }  # fmt: skip
    if carmen is not None:
        summary.update(write_drive_log(carmen, **logged))
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        from .frameview import render_frames
        from .mapview import render_map

        render_map(spec, out / "trajectory.png", title=f"{spec.name}: scripted drive, seed {seed}",
                   trajectories={"true": np.array(path_true), "wheel odometry": np.array(path_odom)})  # fmt: skip
        render_frames(frame, shown, out / "frames.png", title="hottest view of the episode")
        summary["pngs"] = [str(out / "trajectory.png"), str(out / "frames.png")]
    world.close()
    return summary
