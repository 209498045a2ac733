"""SE(2) poses and angle helpers. Frames: ``world`` (map frame, metres, yaw counter-clockwise)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def wrap_angle(a):
    """Wrap an angle (scalar or array) [rad] into [-pi, pi)."""
    if isinstance(a, np.ndarray):
        return (a + np.pi) % (2.0 * np.pi) - np.pi
    return (float(a) + math.pi) % (2.0 * math.pi) - math.pi


def along_path(x: float, y: float, pts: np.ndarray) -> np.ndarray:
    """(n,) [m] the distance from (x, y) along the polyline to each of its points ``pts`` (n, 2)."""
    return np.cumsum(np.hypot(*np.diff(np.vstack([[x, y], pts]), axis=0).T))


@dataclass(frozen=True)
class Pose2:
    """A planar pose: position [m] and heading [rad] of a frame expressed in a parent frame."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0

    def compose(self, other: Pose2) -> Pose2:
        """``self * other``: ``other`` given in this frame, returned in the parent frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            wrap_angle(self.yaw + other.yaw),
        )

    def inverse(self) -> Pose2:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2(-c * self.x - s * self.y, s * self.x - c * self.y, wrap_angle(-self.yaw))

    def between(self, other: Pose2) -> Pose2:
        """The pose of ``other`` seen from this frame: ``self^-1 * other``."""
        return self.inverse().compose(other)

    def transform(self, pts: np.ndarray) -> np.ndarray:
        """Map points (N, 2) from this frame into the parent frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        rot = np.array([[c, -s], [s, c]], dtype=np.float64)
        return np.asarray(pts, dtype=np.float64) @ rot.T + (self.x, self.y)

    def as_array(self) -> np.ndarray:
        """(3,) float64 ``[x, y, yaw]``."""
        return np.array([self.x, self.y, self.yaw], dtype=np.float64)

    def as_matrix(self) -> np.ndarray:
        """(3, 3) homogeneous transform."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return np.array([[c, -s, self.x], [s, c, self.y], [0.0, 0.0, 1.0]])

    def adjoint(self) -> np.ndarray:
        """(3, 3) adjoint of this pose: a correction ``d`` in its own frame (``self * d``) is the
        correction ``adjoint() @ d`` in the parent frame (``D * self``)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return np.array([[c, -s, self.y], [s, c, -self.x], [0.0, 0.0, 1.0]])

    @staticmethod
    def from_matrix(m: np.ndarray) -> Pose2:
        return Pose2(float(m[0, 2]), float(m[1, 2]), float(math.atan2(m[1, 0], m[0, 0])))


def relative_pose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(..., 3) [m, m, rad] pose ``b`` seen from pose ``a`` (``a^-1 b``, ``Pose2.between`` row by
    row); rows are ``x, y, yaw`` and broadcast (one ``a`` against many ``b``)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    d = b[..., :2] - a[..., :2]
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    yaw = wrap_angle(np.asarray(b[..., 2] - a[..., 2]))
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1], yaw], axis=-1)
