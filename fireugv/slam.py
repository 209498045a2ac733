"""``fireugv slam``: a 2D laser log in, a trajectory and a map that fireugv loads out.

``run_log`` feeds every scan of a ``LaserLog`` (``fireugv.mapping.logs``) with its wheel-odometry
reading to a pose estimator (``mapping.pose``, the loop-closing pose graph by default) and draws
the occupancy grid from the final, corrected poses. ``write_outputs`` writes what a user takes away:

=====================  ==========================================================================
``trajectory.tum``     one pose per scan, stamped with the scan's own timestamp (TUM format)
``map.pgm``, ``.yaml`` the grid as a ROS ``map_server`` map (trinary: 0 wall, 254 free, 205 never
                       seen), which ``fireugv maps check`` accepts and ``FireUGV-v0`` loads
``trajectory.png``     the map with the trajectory drawn (and the log's ground truth, if it has one)
``slam.rrd``           a Rerun recording: the map, the trajectory, every ``record_every``-th scan
``summary.json/.md``   scans, time per scan, loop closures verified / accepted / rejected, and the
                       errors against a relations file or the log's ground truth when given
=====================  ==========================================================================
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .config import MappingConfig
from .geometry import Pose2, relative_pose
from .mapping.estimators import final_trajectory, loop_stats, make_pose_estimator
from .mapping.logs import LaserLog, write_tum
from .mapping.occupancy import OccupancyGrid
from .sim.mapgen import ROS_FREE, ROS_OCCUPIED, ROS_UNKNOWN, write_ros_image
from .types import LidarScan

MAP_MARGIN = 2.0  # [m] the grid reaches this far past the farthest return drawn


@dataclass
class SlamResult:
    stamps: np.ndarray
    """(N,) [s] each scan's timestamp"""
    trajectory: np.ndarray
    """(N, 3) corrected ``x, y, yaw`` per scan (map frame: the first scan's pose)"""
    online: np.ndarray
    """(N, 3) the poses as the estimator returned them, scan by scan"""
    grid: OccupancyGrid
    scans: list
    """the scans as mapped (cut to ``max_range``)"""
    stats: dict


def within(scan: LidarScan, max_range: float) -> LidarScan:
    """``scan`` as a sensor of range ``max_range`` would see it: farther returns become no return
    (a long-range laser's far returns are few and noisy, and drawing 80 m beams costs)."""
    if scan.max_range <= max_range:
        return scan
    r = np.where(scan.ranges_m > max_range, np.inf, scan.ranges_m).astype(np.float32)
    return LidarScan(scan.angles_rad, r, float(max_range))


def run_log(log: LaserLog, cfg: MappingConfig, progress=None) -> SlamResult:
    """Every scan of ``log``, cut to ``cfg.max_range``, through the estimator ``cfg.pose`` names;
    the grid from the final poses (``cfg.size`` grows to hold every return drawn)."""
    estimator = make_pose_estimator(cfg)
    online, scans = [], []
    t0 = time.perf_counter()
    for _, scan, odom in log.readings():
        scan = within(scan, cfg.max_range)
        online.append(estimator.update(scan, odom).as_array())
        scans.append(scan)
        if progress is not None:
            progress.update(1)
    online = np.array(online).reshape(-1, 3)
    traj = final_trajectory(estimator, online)
    secs = time.perf_counter() - t0
    reach = float(np.abs(traj[:, :2]).max()) + cfg.max_range + MAP_MARGIN if len(traj) else 10.0
    size = max(cfg.size, 2 * math.ceil(reach))
    grid = OccupancyGrid(dataclasses.replace(cfg, size=float(size)))
    t1 = time.perf_counter()
    grid.rebuild((scan, Pose2(*p)) for scan, p in zip(scans, traj))
    stats = {
        "estimator": estimator.label,
        "scans": len(log),
        "ms_per_scan": 1e3 * secs / max(len(log), 1),
        "map_ms": 1e3 * (time.perf_counter() - t1),
        "fallbacks": int(getattr(estimator, "fallbacks", 0)),
        "distance_m": float(np.sum(np.hypot(*np.diff(traj[:, :2], axis=0).T))),
        "wheel_scale": float(getattr(getattr(estimator, "front", estimator), "wheel_scale", 1.0)),
        **loop_stats(estimator),
    }
    return SlamResult(log.stamps, traj, online, grid, scans, stats)


def map_image(grid: OccupancyGrid, margin: int = 10) -> tuple[np.ndarray, float, float]:
    """``grid`` as a north-up ROS trinary image (0 occupied, 254 free, 205 unseen) cut to the seen
    cells plus ``margin`` cells: ``(image, origin_x, origin_y)``, the origin [m] being the image's
    lower-left corner."""
    spec = grid.spec
    img = np.full(spec.shape, ROS_UNKNOWN, dtype=np.uint8)  # row 0: the lowest y
    img[grid.free()] = ROS_FREE
    img[grid.occupied()] = ROS_OCCUPIED
    seen = np.argwhere(grid.seen)
    r0 = c0 = 0
    if len(seen):
        (r0, c0), (r1, c1) = np.maximum(seen.min(axis=0) - margin, 0), seen.max(axis=0) + margin
        img = img[r0 : r1 + 1, c0 : c1 + 1]
    return np.ascontiguousarray(np.flipud(img)), spec.origin_x + c0 * spec.resolution, \
        spec.origin_y + r0 * spec.resolution  # fmt: skip


def plot_trajectory(result: SlamResult, image, path: str | Path, title: str, truth=None) -> Path:
    """The map (``map_image``'s triple), north up, with the trajectory (and ``truth`` (N, 3), if
    given) drawn over it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .figures import save_figure

    image, x0, y0 = image
    res = result.grid.spec.resolution
    h, w = image.shape
    fig, ax = plt.subplots(figsize=(8, 8 * h / max(w, 1) + 0.5))
    ax.imshow(image, cmap="gray", vmin=0, vmax=255, extent=(x0, x0 + w * res, y0, y0 + h * res))
    if truth is not None:
        ax.plot(truth[:, 0], truth[:, 1], color="tab:green", lw=1.0, label="ground truth")
    ax.plot(result.trajectory[:, 0], result.trajectory[:, 1], color="tab:orange", lw=1.0,
            label=result.stats["estimator"])  # fmt: skip
    ax.plot(*result.trajectory[0, :2], "o", color="tab:orange")
    ax.set_title(title)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return Path(path)


def record(result: SlamResult, image, scans, path: str | Path, every: int = 10) -> Path:
    """A Rerun recording of the run: ``map/occupancy`` (``map_image``'s triple, static, north up),
    ``map/trajectory``, and on the ``scan`` timeline the pose and every ``every``-th scan's returns."""
    from .record import _rerun

    rr = _rerun()
    path = Path(path)
    rec = rr.RecordingStream("fireugv_slam")
    rec.save(path)
    image, x0, y0 = image
    res = result.grid.spec.resolution
    h = image.shape[0]

    def px(xy):  # map metres -> image pixels (x right, y down)
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        return np.stack([(xy[:, 0] - x0) / res, h - (xy[:, 1] - y0) / res], axis=1)

    rec.log("map/occupancy", rr.Image(image), static=True)
    rec.log("map/trajectory", rr.LineStrips2D([px(result.trajectory[:, :2])],
                                              colors=(255, 160, 0)), static=True)  # fmt: skip
    for i in range(0, len(result.trajectory), max(1, every)):
        rec.set_time("scan", sequence=i)
        pose = Pose2(*result.trajectory[i])
        rec.log("map/robot", rr.Points2D(px([pose.x, pose.y]), radii=3.0, colors=(255, 80, 0)))
        rec.log("map/scan", rr.Points2D(px(pose.transform(scans[i].points())), radii=1.0,
                                        colors=(80, 160, 255)))  # fmt: skip
    rec.flush()
    rec.disconnect()
    return path


def summary_table(summary: dict) -> str:
    """The summary as a Markdown table, one row per quantity."""
    lines = ["| quantity | value |", "|---|---:|"]
    for k, v in summary.items():
        if isinstance(v, dict):
            v = ", ".join(f"{a} {b:.4g}" if isinstance(b, float) else f"{a} {b}" for a, b in v.items())
        elif isinstance(v, float):
            v = f"{v:.4g}"
        lines.append(f"| {k} | {v} |")
    return "\n".join(lines)


def write_outputs(result: SlamResult, log: LaserLog, out: str | Path, summary: dict,
                  record_every: int = 10) -> dict:  # fmt: skip
    """Every file of the module docstring's table into ``out``; returns their paths by name."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    image = map_image(result.grid)
    files = {
        "trajectory": write_tum(out / "trajectory.tum", result.stamps, result.trajectory),
        "map": write_ros_image(image[0], result.grid.spec.resolution, image[1:], out / "map.yaml"),
        "png": plot_trajectory(result, image, out / "trajectory.png", f"{Path(log.source).name}: "
                               f"{summary['scans']} scans", truth=_anchored(log.truth)),  # fmt: skip
        "recording": record(result, image, result.scans, out / "slam.rrd", record_every),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    (out / "summary.md").write_text(summary_table(summary) + "\n")
    files.update(summary=out / "summary.json", table=out / "summary.md")
    return {k: str(v) for k, v in files.items()}


def _anchored(truth):
    """(N, 3) ground truth seen from its first pose (the map frame), or None."""
    if truth is None:
        return None
    return relative_pose(truth[:1], truth)
