"""The world-frame heat grid: fire detections projected with depth and the estimated pose, fused
over time with a Bayesian (log-odds) update.

Every pixel within range votes for the cell its 3D point falls in: fire with its probability,
not-fire with the rest. Cells in view are updated (so extinguished fires fade); cells out of view
keep their belief (seen fires are remembered). The grid shares the occupancy grid's ``GridSpec``.

Cells never looked at start at the prior ``l_prior`` (``l_min`` unless set): with a prior above
``l_min`` the grid is also a memory of where the robot has searched. ``searched`` marks every cell
any frame voted on; ``new_searched`` counts those the last update marked for the first time.
"""

from __future__ import annotations

import cv2
import numpy as np

from ..config import PerceptionConfig
from ..geometry import Pose2
from ..grid import GridSpec
from .projection import camera_to_map


class HeatGrid:
    """Log-odds of "a fire is here" over ``spec`` (the SLAM map frame)."""

    def __init__(self, cfg: PerceptionConfig, spec: GridSpec):
        self.cfg, self.spec = cfg, spec
        if not cfg.l_min <= cfg.l_prior < 0.0:
            raise ValueError(
                f"perception.l_prior: {cfg.l_prior} not in [l_min, 0) = [{cfg.l_min}, 0)"
            )
        self.log_odds = np.full(spec.shape, cfg.l_prior, dtype=np.float32)
        self._u8 = np.full(spec.shape, self.prior_u8, dtype=np.uint8)
        self.searched = np.zeros(spec.shape, dtype=bool)
        self.new_searched = self._n_searched = 0
        # per-frame scratch of each cell's largest vote, left all 0 after each update
        self._best = np.zeros(spec.height * spec.width, dtype=np.float32)
        self._samples = np.arange(0.0, cfg.max_range, spec.resolution)  # [m] along see-through rays
        self._kernel = np.ones((3, 3), np.uint8)
        self._rays: tuple = ((), None, None)  # (shape + K, x/z, y/z) of every pixel, made once

    def reset(self) -> None:
        """Forget everything: every cell back at the prior, nothing searched."""
        self.log_odds.fill(self.cfg.l_prior)
        self._u8.fill(self.prior_u8)
        self.searched.fill(False)
        self.new_searched = self._n_searched = 0

    def project(self, depth_m: np.ndarray, K: np.ndarray, T_robot_cam: np.ndarray, pose: Pose2):
        """Map-frame 3D points of every pixel: (H, W, 3) [m] (x, y, z) and the camera's (x, y)."""
        x, y, z, eye = self._points(depth_m, K, T_robot_cam, pose)
        return np.stack([x, y, z], axis=-1), eye

    def _points(self, depth_m, K, T_robot_cam, pose):
        """``project`` as separate (H, W) [m] x, y and z arrays (no stacking), and the eye's (x, y)."""
        key = (depth_m.shape, K.tobytes())
        if self._rays[0] != key:
            h, w = depth_m.shape
            u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
            self._rays = (key, (u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1])
        _, xn, yn = self._rays
        cam = np.stack([xn * depth_m, yn * depth_m, depth_m], axis=-1)
        x, y, z = camera_to_map(cam, T_robot_cam, pose)
        ex, ey, _ = camera_to_map(np.zeros(3), T_robot_cam, pose)  # the camera's own position
        return x, y, z, np.array([ex, ey])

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
        would have blocked the view, so a fire that went out fades. A pixel without a finite
        depth is no return: it votes nothing. A non-finite probability is an error.
        """
        if not np.isfinite(prob).all():
            raise ValueError(
                f"heat grid: the fire probability has {int(np.count_nonzero(~np.isfinite(prob)))} "
                f"non-finite pixels of {prob.size}; the detector's input (thermal registration, "
                "depth) carries NaN or inf"
            )
        c, res = self.cfg, self.spec.resolution
        x, y, z, eye = self._points(depth_m, K, T_robot_cam, pose)
        # a pixel votes fire only if its neighbours agree: silhouette edges (thermal blur,
        # registration) would otherwise project onto the wall behind the fire
        prob = cv2.erode(prob.astype(np.float32), self._kernel)
        in_range = depth_m < c.max_range
        vx, vy, vp = [x[in_range]], [y[in_range]], [prob[in_range]]
        # see-through cells: along each column up to its farthest hit below ``clear_height`` (that
        # ray stayed below it all the way, camera and hit both being lower)
        dist = np.hypot(x - eye[0], y - eye[1])
        low = np.where(z < c.clear_height, np.minimum(dist, c.max_range), -1.0)
        row = np.argmax(low, axis=0)
        cols = np.arange(low.shape[1])
        reach = low[row, cols]
        ok = reach > 2 * res
        if ok.any():
            r, k, t = row[ok], cols[ok], self._samples
            d = dist[r, k]
            keep = t[None, :] < reach[ok, None] - 2 * res
            vx.append((eye[0] + ((x[r, k] - eye[0]) / d)[:, None] * t[None, :])[keep])
            vy.append((eye[1] + ((y[r, k] - eye[1]) / d)[:, None] * t[None, :])[keep])
            vp.append(np.zeros(int(keep.sum()), dtype=np.float32))
        cells, inside = self.spec.flat_cells(np.concatenate(vx), np.concatenate(vy))
        self.new_searched = 0
        if not len(cells):
            return
        # per-cell largest vote, scattered into a scratch grid (cells repeat) and cleared again
        best = self._best
        np.maximum.at(best, cells, np.concatenate(vp)[inside])
        vote = best[cells]
        best[cells] = 0.0
        flat = self.log_odds.reshape(-1)
        # a repeated cell gets the same value each time: each cell is updated once per frame
        flat[cells] = np.clip(
            flat[cells] + vote * c.l_hit + (1.0 - vote) * c.l_miss, c.l_min, c.l_max
        )
        self._u8.reshape(-1)[cells] = self._to_u8(flat[cells])
        # cells repeat: count the grid (tens of µs) rather than np.unique the votes (ms when new)
        self.searched.reshape(-1)[cells] = True
        total = int(np.count_nonzero(self.searched))
        self.new_searched, self._n_searched = total - self._n_searched, total

    def probability(self) -> np.ndarray:
        """(H, W) float32 fire probability."""
        return (1.0 / (1.0 + np.exp(-self.log_odds))).astype(np.float32)

    def _to_u8(self, log_odds: np.ndarray) -> np.ndarray:
        c = self.cfg
        return np.round((log_odds - c.l_min) * (255.0 / (c.l_max - c.l_min))).astype(np.uint8)

    @property
    def prior_u8(self) -> int:
        """The ``as_uint8`` heat of a cell never looked at (0 without a prior above ``l_min``)."""
        return int(self._to_u8(np.float32(self.cfg.l_prior)))

    def as_uint8(self) -> np.ndarray:
        """(H, W) uint8 heat: 0 at ``l_min`` (seen clear; unseen too without a prior) ... 255 at ``l_max``.

        Kept up to date cell by cell in ``update``: reading it costs nothing. Do not write to it.
        """
        return self._u8
