"""Where the camera has seen a door leaf: a map-frame mask of cells that may clear.

A shut door and a wall look the same to a 2D LiDAR (a 6 cm leaf in the wall's line), so a
building whose doors were shut whenever the LiDAR looked maps as closed rooms, and a planner on
that map neither searches behind them nor finds a way to a fire it knows. The RGB camera tells
them apart: a leaf has the colour of a door (the simulator's are brown wood; a real robot would run
a learned door detector over the same image), which no wall, floor, cart or flame has.

Each frame, pixels within the door colour range (HSV: hue, a saturation floor, a value ceiling
that keeps out the flames, which glow at full value) are back-projected with their depth and the
estimated pose. Points between ``door_z`` heights and within ``door_range`` vote for their cell;
a cell that got votes in ``door_frames`` frames is a door cell for the rest of the episode (doors
do not move away: open or shut, the leaf's cells are where passage may open). The mask is grown by
``door_grow`` so the LiDAR's hits on the leaf fall inside it.

Smoke veils colour, so in smoke fewer leaves are seen; without a camera (the LiDAR-only ablation)
no door is.
"""

from __future__ import annotations

import cv2
import numpy as np

from ..config import PerceptionConfig
from ..geometry import Pose2
from ..grid import GridSpec
from .projection import camera_to_map


def door_pixels(rgb: np.ndarray, cfg: PerceptionConfig) -> np.ndarray:
    """(H, W) bool: pixels of door-leaf colour in an RGB image (uint8)."""
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)  # hue 0-180 in OpenCV
    h, s, v = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    lo, hi = cfg.door_hue[0] / 2.0, cfg.door_hue[1] / 2.0
    return (h >= lo) & (h <= hi) & (s >= cfg.door_sat_min * 255) & (v <= cfg.door_val_max * 255)


class DoorGrid:
    """Door-leaf cells over ``spec`` (the SLAM map frame), from RGB-D frames and the pose estimate."""

    def __init__(self, cfg: PerceptionConfig, spec: GridSpec):
        self.cfg, self.spec = cfg, spec
        self.frames = np.zeros(spec.shape, dtype=np.uint8)  # frames that voted for each cell
        self._mask = np.zeros(spec.shape, dtype=bool)
        r = max(0, int(round(cfg.door_grow / spec.resolution)))
        self._grow = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))

    def reset(self) -> None:
        self.frames.fill(0)
        self._mask.fill(False)

    def update(self, rgb: np.ndarray, depth_m: np.ndarray, K: np.ndarray, T_robot_cam: np.ndarray,
               pose: Pose2) -> int:  # fmt: skip
        """Fold one frame in; returns how many cells became door cells."""
        c = self.cfg
        v, u = np.nonzero(door_pixels(rgb, c) & (depth_m < c.door_range))
        if not len(u):
            return 0
        d = depth_m[v, u].astype(np.float64)
        cam = np.stack([(u + 0.5 - K[0, 2]) / K[0, 0] * d, (v + 0.5 - K[1, 2]) / K[1, 1] * d, d], 1)
        x, y, z = camera_to_map(cam, T_robot_cam, pose)
        keep = (z >= c.door_z[0]) & (z <= c.door_z[1])
        if not keep.any():
            return 0
        cells, _ = self.spec.flat_cells(x[keep], y[keep])
        cells = np.unique(cells)  # one vote per cell per frame
        flat = self.frames.reshape(-1)
        was = flat[cells] >= c.door_frames
        flat[cells] = np.minimum(flat[cells].astype(np.int32) + 1, 255).astype(np.uint8)
        new = cells[~was & (flat[cells] >= c.door_frames)]
        if len(new):  # grown in the new cells' bounding box only (margin: the grow radius)
            rows, cols = np.divmod(new, self.spec.width)
            g = self._grow.shape[0] // 2
            r0, c0 = max(rows.min() - g, 0), max(cols.min() - g, 0)
            r1, c1 = rows.max() + g + 1, cols.max() + g + 1
            seed = np.zeros((r1 - r0, c1 - c0), np.uint8)
            seed[rows - r0, cols - c0] = 1
            grown = cv2.dilate(seed, self._grow).astype(bool)
            self._mask[r0:r1, c0:c1] |= grown[: self.spec.height - r0, : self.spec.width - c0]
        return int(len(new))

    def mask(self) -> np.ndarray:
        """(H, W) bool: cells where a door leaf stands or may stand (a view; do not write to it)."""
        return self._mask
