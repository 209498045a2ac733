"""Typed values shared across layers: the action set and the ground-truth snapshot."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from .geometry import Pose2
from .grid import GridSpec

NAV_REACH = (
    0.5  # [m] a fire is reached when the robot's edge is this close to the fire's edge (paper)
)


class Action(IntEnum):
    """The five discrete actions of the robot (``Discrete(5)``)."""

    FORWARD = 0
    TURN_LEFT = 1
    TURN_RIGHT = 2
    IDLE = 3
    SPRAY = 4


@dataclass(frozen=True, eq=False)
class FireTruth:
    """True state of every fire of the episode (n fires; arrays are copies).

    position : (n, 2) float64 [m] world frame
    radius : (n,) float64 [m]
    intensity : (n,) float64 [-] in [0, 1]
    burning : (n,) bool, False once extinguished
    """

    position: np.ndarray
    radius: np.ndarray
    intensity: np.ndarray
    burning: np.ndarray

    @property
    def n_burning(self) -> int:
        return int(self.burning.sum())


@dataclass(frozen=True, eq=False)
class GroundTruth:
    """What really happened at one control step. For reward, metrics, tests and the labelled oracle
    mode only: never an agent's input."""

    step: int
    time_s: float
    robot_pose: Pose2  # world frame
    robot_velocity: tuple[float, float]  # [m/s], [rad/s]
    collided: bool  # the robot ran into something during this step
    collision_with: str | None  # "wall", "door", "cart", "heat_source", "fire" or None
    fires: FireTruth
    extinguished: int  # fires put out during this step
    spraying: bool  # water left the nozzle during this step
    water_used: float  # [l] since reset
    water_left: float  # [l]
    doors_open: np.ndarray  # (n_doors,) [-] open fraction in [0, 1]
    cart_poses: np.ndarray  # (n_carts, 3) [m, m, rad]


# ---------------------------------------------------------------- raw sensor values
# Made by fireugv.sim.sensors, read by mapping and perception: they live here so that those layers
# never import the simulator.


@dataclass(frozen=True, eq=False)
class LidarScan:
    """One 2D scan.

    angles_rad : (n,) float32, robot frame, counter-clockwise from ahead.
    ranges_m : (n,) float32; ``inf`` where nothing was hit within ``max_range``, NaN for a dropout.
    """

    angles_rad: np.ndarray
    ranges_m: np.ndarray
    max_range: float

    def points(self) -> np.ndarray:
        """(k, 2) float64 [m] robot-frame points of the finite returns."""
        ok = np.isfinite(self.ranges_m)
        r, a = self.ranges_m[ok].astype(np.float64), self.angles_rad[ok].astype(np.float64)
        return np.stack([r * np.cos(a), r * np.sin(a)], axis=1)


@dataclass(frozen=True, eq=False)
class CameraFrame:
    """One RGB-D frame.

    rgb : (H, W, 3) uint8.
    depth_m : (H, W) float32 [m], distance along the optical axis (``far`` where nothing is seen).
    segmentation : (H, W) int32 PyBullet body id per pixel, -1 for none.
    intrinsics : (3, 3) float64 pinhole matrix K.
    extrinsics : (4, 4) float64 ``T_robot_camera``.
    """

    rgb: np.ndarray
    depth_m: np.ndarray
    segmentation: np.ndarray
    intrinsics: np.ndarray
    extrinsics: np.ndarray


@dataclass(frozen=True, eq=False)
class ThermalFrame:
    """One thermal frame: ``temperature_c`` (h, w) float32 [degC], with its own K and extrinsics."""

    temperature_c: np.ndarray
    intrinsics: np.ndarray
    extrinsics: np.ndarray


@dataclass(frozen=True)
class OdometryReading:
    """Wheel odometry: ``delta`` since the last reading (previous robot frame) and the integrated
    ``pose`` in the odometry frame (the pose at reset), both with drift; measured ``v`` [m/s], ``w`` [rad/s]."""

    delta: Pose2
    pose: Pose2
    v: float
    w: float


@dataclass(frozen=True, eq=False)
class Belief:
    """What the robot believes, for planners: the SLAM occupancy and heat grids over ``spec`` (the
    start-anchored map frame) and the estimated pose. The same inputs the DQN's observation is cut
    from; never ground truth (unless the labelled oracle pose mode is on).

    occupancy : (H, W) uint8, 0 free ... 255 occupied, 128 unknown.
    heat : (H, W) uint8, 0 no fire ... 255 surely fire.
    searched : (H, W) bool, cells the camera has looked at (None: not tracked).
    passable : (H, W) bool, cells that may clear when blocked: from the sensors, where the camera
        has seen a door leaf (``fireugv.perception.doors``; None with door mapping off); from the
        labelled oracle (``fireugv.oracle``), the door leaves that move and the carts.
    scan : (k, 2) float64 [m], the latest LiDAR scan's returns in the robot's frame (x ahead, y
        left): what stands round the robot now, where the map's log-odds lag behind a moving cart
        (None: not given).
    seen : (H, W) bool, cells a LiDAR beam has passed or ended in: a cell the map holds unknown
        but has seen is a moving thing's wake (log-odds on their way between occupied and free),
        not unexplored space (None: not given).
    """

    occupancy: np.ndarray
    heat: np.ndarray
    spec: GridSpec
    pose: Pose2
    searched: np.ndarray | None = None
    passable: np.ndarray | None = None
    scan: np.ndarray | None = None
    seen: np.ndarray | None = None
