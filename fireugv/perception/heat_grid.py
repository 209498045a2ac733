"""The world-frame heat grid: fire detections projected with depth and the estimated pose, fused
over time with a Bayesian (log-odds) update.

Every pixel within range votes for the cell its 3D point falls in: fire with its probability,
not-fire with the rest. Cells in view are updated (so extinguished fires fade); cells out of view
keep their belief (seen fires are remembered). The grid shares the occupancy grid's ``GridSpec``.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ..config import PerceptionConfig
from ..geometry import Pose2
from ..grid import GridSpec


class HeatGrid:
    """Log-odds of "a fire is here" over ``spec`` (the SLAM map frame)."""

    def __init__(self, cfg: PerceptionConfig, spec: GridSpec):
        self.cfg, self.spec = cfg, spec
        self.log_odds = np.full(spec.shape, cfg.l_min, dtype=np.float32)
        self._u8 = np.zeros(spec.shape, dtype=np.uint8)

    def reset(self) -> None:
        """Forget everything: every cell at ``l_min`` (no fire believed anywhere)."""
        self.log_odds.fill(self.cfg.l_min)
        self._u8.fill(0)

    def project(self, depth_m: np.ndarray, K: np.ndarray, T_robot_cam: np.ndarray, pose: Pose2):
        """Map-frame 3D points of every pixel: (H, W, 3) [m] (x, y, z) and the camera's (x, y)."""
        h, w = depth_m.shape
        u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        cam = np.stack(
            [(u - K[0, 2]) / K[0, 0] * depth_m, (v - K[1, 2]) / K[1, 1] * depth_m, depth_m], axis=-1
        )
        robot = cam @ T_robot_cam[:3, :3].T + T_robot_cam[:3, 3]
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        x = pose.x + c * robot[..., 0] - s * robot[..., 1]
        y = pose.y + s * robot[..., 0] + c * robot[..., 1]
        eye = (
            pose.x + c * T_robot_cam[0, 3] - s * T_robot_cam[1, 3],
            pose.y + s * T_robot_cam[0, 3] + c * T_robot_cam[1, 3],
        )
        return np.stack([x, y, robot[..., 2]], axis=-1), np.array(eye)

    def update(
        self,
        prob: np.ndarray,
        depth_m: np.ndarray,
        K: np.ndarray,
        T_robot_cam: np.ndarray,
        pose: Pose2,
    ) -> None:
        """Fold one frame's per-pixel fire probability (H, W) into the grid.

        Cells where pixels land vote with the pixels' largest probability. Cells the camera saw
        through low down (before each column's farthest low hit) vote "no fire": a fire there
        would have blocked the view, so a fire that went out fades.
        """
        c, res = self.cfg, self.spec.resolution
        pts, eye = self.project(depth_m, K, T_robot_cam, pose)
        # a pixel votes fire only if its neighbours agree: silhouette edges (thermal blur,
        # registration) would otherwise project onto the wall behind the fire
        prob = cv2.erode(prob.astype(np.float32), np.ones((3, 3), np.uint8))
        in_range = depth_m < c.max_range
        hit_xy, hit_p = pts[in_range][:, :2], prob[in_range]
        # see-through cells: along each column up to its farthest hit below ``clear_height`` (that
        # ray stayed below it all the way, camera and hit both being lower)
        dist = np.hypot(pts[..., 0] - eye[0], pts[..., 1] - eye[1])
        low = np.where(pts[..., 2] < c.clear_height, np.minimum(dist, c.max_range), -1.0)
        row = np.argmax(low, axis=0)
        cols = np.arange(low.shape[1])
        reach = low[row, cols]
        ok = reach > 2 * res
        if ok.any():
            direction = (pts[row[ok], cols[ok], :2] - eye) / dist[row[ok], cols[ok], None]
            t = np.arange(0.0, c.max_range, res)
            keep = t[None, :] < reach[ok, None] - 2 * res
            ray_xy = eye + direction[:, None, :] * t[None, :, None]
            hit_xy = np.concatenate([hit_xy, ray_xy[keep]])
            hit_p = np.concatenate([hit_p, np.zeros(int(keep.sum()), dtype=np.float32)])
        rc, inside = self.spec.world_to_cell(hit_xy)
        if not inside.any():
            return
        cells = rc[inside, 0] * self.spec.width + rc[inside, 1]
        seen, which = np.unique(cells, return_inverse=True)
        best = np.zeros(len(seen), dtype=np.float32)
        np.maximum.at(best, which, hit_p[inside])
        flat = self.log_odds.reshape(-1)
        flat[seen] = np.clip(
            flat[seen] + best * c.l_hit + (1.0 - best) * c.l_miss, c.l_min, c.l_max
        )
        self._u8.reshape(-1)[seen] = self._to_u8(flat[seen])

    def probability(self) -> np.ndarray:
        """(H, W) float32 fire probability."""
        return (1.0 / (1.0 + np.exp(-self.log_odds))).astype(np.float32)

    def _to_u8(self, log_odds: np.ndarray) -> np.ndarray:
        c = self.cfg
        return np.round((log_odds - c.l_min) * (255.0 / (c.l_max - c.l_min))).astype(np.uint8)

    def as_uint8(self) -> np.ndarray:
        """(H, W) uint8 heat: 0 at ``l_min`` (unseen or seen clear) ... 255 at ``l_max``.

        Kept up to date cell by cell in ``update``: reading it costs nothing. Do not write to it.
        """
        return self._u8
