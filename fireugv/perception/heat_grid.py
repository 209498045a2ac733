"""The world-frame heat grid: fire detections projected with depth and the estimated pose, fused
over time with a Bayesian (log-odds) update.

Every pixel within range votes for the cell its 3D point falls in: fire with its probability,
not-fire with the rest. Cells in view are updated (so extinguished fires fade); cells out of view
keep their belief (seen fires are remembered). The grid shares the occupancy grid's ``GridSpec``.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import PerceptionConfig
from ..geometry import Pose2
from ..grid import GridSpec


class HeatGrid:
    """Log-odds of "a fire is here" over ``spec`` (the SLAM map frame)."""

    def __init__(self, cfg: PerceptionConfig, spec: GridSpec):
        self.cfg, self.spec = cfg, spec
        self.log_odds = np.full(spec.shape, cfg.l_min, dtype=np.float32)

    def reset(self) -> None:
        """Forget everything: every cell at ``l_min`` (no fire believed anywhere)."""
        self.log_odds.fill(self.cfg.l_min)

    def project(self, depth_m: np.ndarray, K: np.ndarray, T_robot_cam: np.ndarray, pose: Pose2):
        """(N, 2) map-frame points of the pixels within range, and their flat pixel indices."""
        h, w = depth_m.shape
        u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        ok = (depth_m < self.cfg.max_range).ravel()
        d = depth_m.ravel()[ok]
        rays = np.stack(
            [(u.ravel()[ok] - K[0, 2]) / K[0, 0] * d, (v.ravel()[ok] - K[1, 2]) / K[1, 1] * d, d]
        )
        robot = T_robot_cam[:3, :3] @ rays + T_robot_cam[:3, 3:4]
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        xy = np.stack(
            [pose.x + c * robot[0] - s * robot[1], pose.y + s * robot[0] + c * robot[1]], axis=1
        )
        return xy, np.flatnonzero(ok)

    def update(
        self,
        prob: np.ndarray,
        depth_m: np.ndarray,
        K: np.ndarray,
        T_robot_cam: np.ndarray,
        pose: Pose2,
    ) -> None:
        """Fold one frame's per-pixel fire probability (H, W) into the grid."""
        xy, idx = self.project(depth_m, K, T_robot_cam, pose)
        rc, inside = self.spec.world_to_cell(xy)
        if not inside.any():
            return
        cells = rc[inside, 0] * self.spec.width + rc[inside, 1]
        p = prob.ravel()[idx][inside]
        best = np.zeros(self.log_odds.size, dtype=np.float32)
        seen = np.zeros(self.log_odds.size, dtype=bool)
        np.maximum.at(best, cells, p)
        seen[cells] = True
        c = self.cfg
        flat = self.log_odds.reshape(-1)
        flat[seen] = np.clip(
            flat[seen] + best[seen] * c.l_hit + (1.0 - best[seen]) * c.l_miss, c.l_min, c.l_max
        )

    def probability(self) -> np.ndarray:
        """(H, W) float32 fire probability."""
        return (1.0 / (1.0 + np.exp(-self.log_odds))).astype(np.float32)

    def as_uint8(self) -> np.ndarray:
        """(H, W) uint8 heat: 0 at ``l_min`` (unseen or seen clear) ... 255 at ``l_max``."""
        c = self.cfg
        return np.round((self.log_odds - c.l_min) * (255.0 / (c.l_max - c.l_min))).astype(np.uint8)
