"""Typed values shared across layers: the action set and the ground-truth snapshot."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from .geometry import Pose2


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
