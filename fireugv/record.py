"""Episode recordings as Rerun ``.rrd`` files: the one place that imports ``rerun``.

``make_recorder(path)`` gives a ``RerunRecorder`` (its own ``rerun.RecordingStream`` saving to
``path``; no viewer, no network, no global Rerun state) or, for ``None``, a ``NullRecorder`` with the
same three verbs doing nothing, so an episode loop never asks ``if record:``::

    rec = make_recorder(args.record)          # None -> NullRecorder
    obs, info = env.reset(seed=0)
    rec.start(env.unwrapped)
    for _ in range(n):
        obs, r, term, trunc, info = env.step(a)
        cum += r
        rec.log(env.unwrapped, a, r, cum)
    rec.close()

Entity tree, on the one ``step`` sequence timeline (``GroundTruth.step``; ``start`` logs step 0):

==========================  =================  ==================================================
entity                      archetype          meaning
==========================  =================  ==================================================
``maps/true``               Image (static)     true static occupancy, north up (255 = wall)
``world/walls``             LineStrips2D (s)   wall outlines
``world/fires``             Points2D           fires: radius, colour by intensity (grey when out)
``world/doors``             LineStrips2D       door leaves, green when open, red when closed
``world/carts``             LineStrips2D       cart outlines
``world/lidar``             Points2D           LiDAR returns, drawn through the true pose
``robot/pose_true``         Arrows2D           true pose (heading arrow)
``robot/pose_est``          Arrows2D           estimated pose, shown in the world frame
``robot/trajectory_true``   LineStrips2D       true trajectory so far
``robot/trajectory_est``    LineStrips2D       estimated trajectory so far
``sensors/rgb``             Image              last RGB frame (when a new one was taken)
``sensors/thermal``         DepthImage         thermal camera temperature [degC], Inferno
``sensors/fused``           Image              fused fire probability, uint8 0..255
``maps/occupancy``          Image              SLAM occupancy (map frame), north up
``maps/heat``               Image              heat-grid belief (map frame), north up
``agent/action``            Scalars + TextLog  action index; ``agent/action_name`` its name
``metrics/reward``          Scalars            step reward
``metrics/cum_reward``      Scalars            cumulative reward
``metrics/burning``         Scalars            fires still burning
==========================  =================  ==================================================

``world/*``, ``robot/*`` and ``maps/true`` share one 2D space: pixels of the north-up true map
(``x`` right, ``y`` down), so they overlay in the default blueprint's "world" view. The estimated
pose lives in the start-anchored SLAM map frame; it is drawn in the world frame through the true
start pose (the first ``truth.robot_pose`` after reset).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from .errors import FireUGVError
from .geometry import Pose2
from .types import Action

TIMELINE = "step"
LIDAR_DOT_M = 0.04  # [m] radius of a drawn LiDAR return
_INSTALL_HINT = "rerun-sdk is needed for recordings: pip install 'rerun-sdk==0.41.*'"


def _rerun():
    """``import rerun`` with an error naming what to install."""
    try:
        import rerun
    except ImportError as e:  # pragma: no cover - rerun-sdk is a dependency
        raise FireUGVError(_INSTALL_HINT) from e
    return rerun


# ---------------------------------------------------------------- recorders
class NullRecorder:
    """A recorder that records nothing (``make_recorder(None)``)."""

    path = None

    def start(self, env) -> None:
        """Nothing to log at reset."""

    def log(self, env, action: int, reward: float, cum_reward: float) -> None:
        """Nothing to log per step."""

    def close(self) -> None:
        """Nothing to close."""


class RerunRecorder:
    """Records one or more episodes of a ``FireUGVEnv`` into an ``.rrd`` file.

    Parameters
    ----------
    path : str or Path
        the ``.rrd`` file to write (its folder is created).
    name : str
        the Rerun application id.
    """

    def __init__(self, path: str | Path, name: str = "fireugv"):
        rr = _rerun()
        self._rr = rr
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.rec = rr.RecordingStream(name)  # our own stream: never the global default
        self.rec.save(self.path, default_blueprint=_blueprint())
        self._start: Pose2 | None = None
        self._traj_true: list[np.ndarray] = []
        self._traj_est: list[np.ndarray] = []
        self._frames = None

    # ---------------------------------------------------------- verbs
    def start(self, env) -> None:
        """At reset: the static map and walls, then step 0 of the episode."""
        rr, rec, spec = self._rr, self.rec, env.world.spec
        self._grid = spec.grid
        self._start = env.truth.robot_pose
        self._traj_true, self._traj_est, self._frames = [], [], None
        rec.log(
            "maps/true", rr.Image(_north_up(spec.occupancy.astype(np.uint8) * 255)), static=True
        )
        walls = [self._px(b.corners()) for b in spec.walls]
        rec.log("world/walls", rr.LineStrips2D(_closed(walls), colors=(200, 200, 200)), static=True)
        self._log_state(env)

    def log(self, env, action: int, reward: float, cum_reward: float) -> None:
        """Once per step, after ``env.step``: the state and the agent's action and reward."""
        rr, rec = self._rr, self.rec
        self._log_state(env)
        rec.log("agent/action", rr.Scalars(float(int(action))))
        rec.log("agent/action_name", rr.TextLog(_action_name(action)))
        rec.log("metrics/reward", rr.Scalars(float(reward)))
        rec.log("metrics/cum_reward", rr.Scalars(float(cum_reward)))

    def close(self) -> None:
        """Flush and close the file (the footer is written on disconnect)."""
        self.rec.flush()
        self.rec.disconnect()

    # ---------------------------------------------------------- pieces
    def _log_state(self, env) -> None:
        rr, rec, truth, world = self._rr, self.rec, env.truth, env.world
        rec.set_time(TIMELINE, sequence=int(truth.step))
        self._log_fires(truth.fires)
        self._log_actors(world, truth)
        self._log_scan(env.last_scan, truth.robot_pose)
        pose_est = self._start.compose(env.pose_estimate)  # SLAM map frame -> world frame
        self._log_pose("true", truth.robot_pose, self._traj_true, (40, 120, 255))
        self._log_pose("est", pose_est, self._traj_est, (255, 160, 0))
        rec.log("maps/occupancy", rr.Image(_north_up(env.occupancy.as_uint8())))
        rec.log("maps/heat", rr.Image(_north_up(env.heat.as_uint8())))
        rec.log("metrics/burning", rr.Scalars(float(truth.fires.n_burning)))
        frames = getattr(env, "last_frames", None)
        if frames is not None and frames is not self._frames:  # a new camera frame this step
            self._frames = frames
            rgb, thermal, fused = frames
            rec.log("sensors/rgb", rr.Image(rgb.rgb))
            rec.log("sensors/thermal", rr.DepthImage(thermal.temperature_c, colormap="Inferno"))
            prob = np.clip(np.rint(np.asarray(fused) * 255.0), 0, 255).astype(np.uint8)
            rec.log("sensors/fused", rr.Image(prob))

    def _log_fires(self, fires) -> None:
        if len(fires.radius) == 0:
            self.rec.log("world/fires", self._rr.Points2D(np.zeros((0, 2))))
            return
        heat = np.clip(fires.intensity, 0.0, 1.0)
        colors = np.stack([255 * np.ones_like(heat), 200 * (1 - heat), 0 * heat], axis=1)
        colors[~fires.burning] = (120, 120, 120)
        labels = [f"{i:.2f}" if b else "out" for i, b in zip(fires.intensity, fires.burning)]
        self.rec.log(
            "world/fires",
            self._rr.Points2D(
                self._px(fires.position),
                radii=fires.radius / self._grid.resolution,
                colors=colors.astype(np.uint8),
                labels=labels,
            ),
        )

    def _log_actors(self, world, truth) -> None:
        rr, thick = self._rr, world.cfg.doors.thickness
        leaves, colors = [], []
        for door, frac in zip(world.doors, truth.doors_open):
            x, y, yaw = door.leaf_pose(float(frac))
            leaves.append(self._px(_corners(x, y, door.spec.width, thick, yaw)))
            colors.append((0, 200, 0) if frac > 0.5 else (220, 0, 0))
        self.rec.log("world/doors", rr.LineStrips2D(_closed(leaves), colors=colors or None))
        carts = [
            self._px(_corners(x, y, c.spec.length, c.spec.width, yaw))
            for c, (x, y, yaw) in zip(world.carts, truth.cart_poses)
        ]
        self.rec.log("world/carts", rr.LineStrips2D(_closed(carts), colors=(160, 80, 200)))

    def _log_scan(self, scan, pose: Pose2) -> None:
        """The scan's returns (robot frame; no-return beams left out) in the world view."""
        points = self._px(pose.transform(scan.points()))
        radii = LIDAR_DOT_M / self._grid.resolution
        self.rec.log("world/lidar", self._rr.Points2D(points, radii=radii, colors=(0, 220, 220)))

    def _log_pose(self, which: str, pose: Pose2, traj: list, color) -> None:
        rr = self._rr
        origin = self._px(np.array([[pose.x, pose.y]]))
        tip = self._px(
            np.array([[pose.x + 0.4 * np.cos(pose.yaw), pose.y + 0.4 * np.sin(pose.yaw)]])
        )
        self.rec.log(
            f"robot/pose_{which}", rr.Arrows2D(origins=origin, vectors=tip - origin, colors=color)
        )
        traj.append(origin[0])
        self.rec.log(f"robot/trajectory_{which}", rr.LineStrips2D([np.array(traj)], colors=color))

    def _px(self, xy: np.ndarray) -> np.ndarray:
        """(n, 2) [m] world -> (n, 2) pixel coordinates of the north-up true-map image."""
        g, xy = self._grid, np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        col = (xy[:, 0] - g.origin_x) / g.resolution
        row = g.height - (xy[:, 1] - g.origin_y) / g.resolution
        return np.stack([col, row], axis=1)


def make_recorder(path: str | Path | None, name: str = "fireugv"):
    """``RerunRecorder(path)``, or a ``NullRecorder`` when ``path`` is None."""
    return NullRecorder() if path is None else RerunRecorder(path, name)


# ---------------------------------------------------------------- read-back and replay
def read_recording(path: str | Path) -> dict:
    """Summary of an ``.rrd`` file, read back with ``rerun.chunk.RrdReader`` (the one read-back).

    Returns
    -------
    dict with ``path`` (str), ``application_id`` (str), ``entities`` (sorted list of entity paths,
    without the leading ``/``, internal ``__...`` ones left out), ``steps`` (sorted list of the
    ``step`` timeline's values), ``n_steps`` (their count), ``rows`` (entity -> rows logged) and
    ``entity_steps`` (entity -> sorted list of the steps it has data at; static entities have none).
    """
    path = _check_rrd(path)
    from rerun.chunk import RrdReader

    try:
        reader = RrdReader(path)
        recordings = reader.recordings()
    except Exception as e:  # a truncated or foreign file: rerun says what it found
        raise FireUGVError(f"{path}: not a readable Rerun recording ({e})") from e
    if not recordings:
        raise FireUGVError(f"{path}: expected a Rerun recording, found none in the file")
    rows: dict[str, int] = {}
    entity_steps: dict[str, set[int]] = {}
    for chunk in reader.stream(store=recordings[0]):
        entity = chunk.entity_path.lstrip("/")
        if entity.startswith("__"):
            continue
        rows[entity] = rows.get(entity, 0) + chunk.num_rows
        at = entity_steps.setdefault(entity, set())
        if TIMELINE in chunk.timeline_names:
            at.update(
                v for v in chunk.to_record_batch().column(TIMELINE).to_pylist() if v is not None
            )
    steps = set().union(*entity_steps.values())
    return {
        "path": str(path),
        "application_id": recordings[0].application_id,
        "entities": sorted(rows),
        "steps": sorted(steps),
        "n_steps": len(steps),
        "rows": rows,
        "entity_steps": {e: sorted(at) for e, at in entity_steps.items()},
    }


def replay(path: str | Path) -> int:
    """Open ``path`` in the Rerun viewer; without a display, print how to view it and a summary.

    Returns the exit code (0). Raises ``FireUGVError`` for a missing or non-``.rrd`` file.
    """
    path = _check_rrd(path)
    viewer = shutil.which("rerun")
    if viewer and _has_display():
        subprocess.Popen([viewer, str(path)], start_new_session=True)  # the viewer outlives us
        return 0
    summary = read_recording(path)
    why = "no display" if viewer else "no `rerun` viewer on PATH"
    print(f"{path}: cannot open the Rerun viewer here ({why}). On a machine with a viewer run:")
    print(f"    rerun {path}")
    print(f"{summary['n_steps']} steps, {len(summary['entities'])} entities:")
    for entity in summary["entities"]:
        print(f"    {entity}  ({summary['rows'][entity]} rows)")
    return 0


# ---------------------------------------------------------------- helpers
def _check_rrd(path: str | Path) -> Path:
    path = Path(path)
    if path.suffix != ".rrd":
        raise FireUGVError(f"{path}: expected a Rerun .rrd file, got suffix {path.suffix!r}")
    if not path.is_file():
        raise FireUGVError(f"{path}: no such recording")
    return path


def _has_display() -> bool:
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _blueprint():
    """The default layout: the world view, the SLAM grids, the cameras and the curves."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(
                name="world", origin="/", contents=["maps/true", "world/**", "robot/**"]
            ),
            rrb.Vertical(
                rrb.Horizontal(
                    rrb.Spatial2DView(name="occupancy", origin="maps/occupancy"),
                    rrb.Spatial2DView(name="heat", origin="maps/heat"),
                ),
                rrb.Horizontal(
                    rrb.Spatial2DView(name="rgb", origin="sensors/rgb"),
                    rrb.Spatial2DView(name="thermal", origin="sensors/thermal"),
                    rrb.Spatial2DView(name="fused", origin="sensors/fused"),
                ),
                rrb.Horizontal(
                    rrb.TimeSeriesView(name="metrics", origin="metrics"),
                    rrb.TimeSeriesView(name="agent", origin="agent"),
                ),
            ),
        ),
        collapse_panels=True,
    )


def _north_up(grid: np.ndarray) -> np.ndarray:
    """A grid with row 0 at the smallest ``y`` -> an image with north at the top."""
    return np.ascontiguousarray(np.flipud(grid))


def _corners(cx: float, cy: float, w: float, h: float, yaw: float) -> np.ndarray:
    """(4, 2) [m] corners of a ``w`` x ``h`` box centred at ``(cx, cy)`` turned by ``yaw``."""
    c, s = np.cos(yaw), np.sin(yaw)
    half = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64) * (w / 2, h / 2)
    return half @ np.array([[c, -s], [s, c]]).T + (cx, cy)


def _closed(polygons: list[np.ndarray]) -> list[np.ndarray]:
    """Close each polygon's outline for ``LineStrips2D``."""
    return [np.vstack([p, p[:1]]) for p in polygons]


def _action_name(action) -> str:
    try:
        return Action(int(action)).name.lower()
    except ValueError:
        return str(action)
