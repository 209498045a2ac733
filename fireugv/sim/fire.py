"""Fires: intensity that grows while unattended and falls under water mist.

Intensity ``I`` in [0, 1] follows logistic growth ``dI/dt = g I (1 - I)`` and drops by ``s * e`` per
second under spray exposure ``e`` in [0, 1]. A fire is extinguished once ``I`` has stayed below the
threshold for ``sustain_steps`` consecutive steps (the paper's "sustained thermal drop").
"""

from __future__ import annotations

import math

import numpy as np

from ..config import FireConfig, SprayConfig
from ..geometry import Pose2, wrap_angle
from ..types import FireTruth


class FireModel:
    """State and dynamics of the fires of one episode."""

    def __init__(self, cfg: FireConfig):
        self.cfg = cfg
        self.reset(np.zeros((0, 2)), np.zeros(0), np.zeros(0))

    def reset(self, position: np.ndarray, radius: np.ndarray, intensity: np.ndarray) -> None:
        """Start an episode with fires at ``position`` (n, 2) [m], ``radius`` (n,) [m], ``intensity`` (n,)."""
        self.position = np.asarray(position, dtype=np.float64).reshape(-1, 2).copy()
        self.radius = np.asarray(radius, dtype=np.float64).copy()
        self.intensity = np.asarray(intensity, dtype=np.float64).copy()
        self.burning = np.ones(len(self.radius), dtype=bool)
        self._below = np.zeros(len(self.radius), dtype=np.int64)

    def step(self, dt: float, exposure: np.ndarray) -> int:
        """Advance ``dt`` [s] with spray ``exposure`` (n,) in [0, 1]; return how many went out."""
        cfg, i = self.cfg, self.intensity
        grow = cfg.growth_rate * i * (1.0 - i) * dt
        drop = cfg.suppression_rate * np.asarray(exposure, dtype=np.float64) * dt
        self.intensity = np.where(self.burning, np.clip(i + grow - drop, 0.0, 1.0), 0.0)
        below = self.burning & (self.intensity < cfg.extinguish_threshold)
        self._below = np.where(below, self._below + 1, 0)
        out = below & (self._below >= cfg.sustain_steps)
        self.burning &= ~out
        self.intensity[out] = 0.0
        return int(out.sum())

    def truth(self) -> FireTruth:
        return FireTruth(
            self.position.copy(), self.radius.copy(), self.intensity.copy(), self.burning.copy()
        )


def spray_exposure(
    nozzle: Pose2, position: np.ndarray, radius: np.ndarray, cfg: SprayConfig
) -> np.ndarray:
    """(n,) exposure in {0, 1} of each fire to the spray cone from ``nozzle`` (world frame).

    A fire is exposed when its edge is within ``cfg.range`` of the nozzle and some part of its disc
    lies inside the cone of half-angle ``cfg.half_angle`` about the nozzle's heading.
    """
    if len(radius) == 0:
        return np.zeros(0)
    d = position - (nozzle.x, nozzle.y)
    dist = np.hypot(d[:, 0], d[:, 1])
    bearing = np.abs(wrap_angle(np.arctan2(d[:, 1], d[:, 0]) - nozzle.yaw))
    widen = np.arcsin(np.clip(radius / np.maximum(dist, 1e-9), 0.0, 1.0))
    in_cone = (bearing <= cfg.half_angle + widen) | (dist <= radius)
    in_range = dist - radius <= cfg.range
    return (in_cone & in_range).astype(np.float64)


def flame_rgba(intensity: float, burning: bool) -> tuple[float, float, float, float]:
    """Colour of a fire's visual body: yellow-orange flame by intensity, charcoal once out."""
    if not burning:
        return (0.12, 0.11, 0.10, 1.0)
    i = min(max(intensity, 0.0), 1.0)
    return (1.0, 0.35 + 0.45 * math.sqrt(i), 0.05 + 0.1 * i, 1.0)
