"""Wall geometry: merging occupied cells into few boxes, and rasterizing boxes back into a grid."""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..grid import GridSpec


@dataclass(frozen=True)
class Box:
    """A solid box standing on the floor: centre [m], size [m] along its own axes, yaw [rad]."""

    cx: float
    cy: float
    w: float
    h: float
    yaw: float = 0.0

    def corners(self) -> np.ndarray:
        """(4, 2) [m] world corners, counter-clockwise."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        half = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64) * (
            self.w / 2,
            self.h / 2,
        )
        return half @ np.array([[c, s], [-s, c]]) + (self.cx, self.cy)


def segment_box(x0: float, y0: float, x1: float, y1: float, thickness: float) -> Box:
    """The box of a wall segment from (x0, y0) to (x1, y1) [m], ``thickness`` [m] across.

    The box extends ``thickness / 2`` past each end point so that segments meeting at a corner close it.
    """
    length = math.hypot(x1 - x0, y1 - y0)
    return Box(
        (x0 + x1) / 2, (y0 + y1) / 2, length + thickness, thickness, math.atan2(y1 - y0, x1 - x0)
    )


def merge_cells(mask: np.ndarray) -> list[tuple[int, int, int, int]]:
    """Cover the True cells of ``mask`` with few axis-aligned rectangles, exactly (no overlap).

    Runs of True cells are found per row (vectorized), and a run that repeats the previous row's
    run with the same columns extends that rectangle downwards. Straight walls become one rectangle
    each, so a typical floor plan of millions of cells gives hundreds of boxes.

    Returns ``(row0, col0, row1, col1)`` per rectangle, end-exclusive.
    """
    mask = np.asarray(mask, dtype=bool)
    h, w = mask.shape
    padded = np.zeros((h, w + 2), dtype=np.int8)
    padded[:, 1:-1] = mask
    edges = np.diff(padded, axis=1)
    rows_s, cols_s = np.nonzero(edges == 1)
    _, cols_e = np.nonzero(edges == -1)  # same row order, one end per start
    bounds = np.searchsorted(rows_s, np.arange(h + 1))
    rects: list[tuple[int, int, int, int]] = []
    open_rects: dict[tuple[int, int], int] = {}  # (col0, col1) -> row0
    for r in range(h):
        lo, hi = bounds[r], bounds[r + 1]
        runs = set(zip(cols_s[lo:hi].tolist(), cols_e[lo:hi].tolist()))
        for key in [k for k in open_rects if k not in runs]:
            rects.append((open_rects.pop(key), key[0], r, key[1]))
        for key in runs:
            open_rects.setdefault(key, r)
    rects.extend((r0, c0, h, c1) for (c0, c1), r0 in open_rects.items())
    return rects


def cells_to_boxes(mask: np.ndarray, grid: GridSpec) -> list[Box]:
    """World boxes covering the True cells of ``mask`` (shape ``grid.shape``)."""
    res = grid.resolution
    return [
        Box(
            grid.origin_x + (c0 + c1) * res / 2,
            grid.origin_y + (r0 + r1) * res / 2,
            (c1 - c0) * res,
            (r1 - r0) * res,
        )
        for r0, c0, r1, c1 in merge_cells(mask)
    ]


def rasterize_boxes(boxes, grid: GridSpec, inflate: float = 0.0) -> np.ndarray:
    """(height, width) bool: cells covered by any of ``boxes`` (grown by ``inflate`` [m])."""
    img = np.zeros(grid.shape, dtype=np.uint8)
    res = grid.resolution
    for b in boxes:
        grown = Box(b.cx, b.cy, b.w + 2 * inflate, b.h + 2 * inflate, b.yaw)
        pts = (grown.corners() - (grid.origin_x, grid.origin_y)) / res - 0.5
        # fillPoly rounds vertices to pixel centres; 4 fractional bits keep sub-cell accuracy.
        cv2.fillPoly(img, [np.round(pts * 16).astype(np.int32)], 1, lineType=cv2.LINE_8, shift=4)
    return img.astype(bool)
