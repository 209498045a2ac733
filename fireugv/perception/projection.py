"""Camera-frame points into the SLAM map frame: the one transform the heat grid and the door
grid share (``T_robot_camera``, then the estimated robot pose)."""

from __future__ import annotations

import math

import numpy as np

from ..geometry import Pose2


def camera_to_map(cam: np.ndarray, T_robot_cam: np.ndarray, pose: Pose2):
    """(..., 3) [m] camera-frame points -> map-frame x, y (..., each) and height above the robot
    frame's origin z (...,) [m]."""
    robot = cam @ T_robot_cam[:3, :3].T + T_robot_cam[:3, 3]
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    x = pose.x + c * robot[..., 0] - s * robot[..., 1]
    y = pose.y + s * robot[..., 0] + c * robot[..., 1]
    return x, y, robot[..., 2]
