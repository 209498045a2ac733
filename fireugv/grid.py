"""``GridSpec``: the one owner of world <-> cell conversion for every 2D grid.

Cell ``(row, col)``: row 0 is the row at the smallest ``y`` (ROS ``map_server`` images are flipped
on load so that this holds for them too), col 0 at the smallest ``x``. Arrays are ``(height, width)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class GridSpec:
    """A regular grid over the plane.

    Parameters
    ----------
    origin_x, origin_y : float
        [m] world position of the lower-left corner of cell (0, 0).
    resolution : float
        [m] side of one square cell.
    width, height : int
        number of columns (x) and rows (y).
    """

    origin_x: float
    origin_y: float
    resolution: float
    width: int
    height: int

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)``: the shape of an array over this grid."""
        return (self.height, self.width)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """[m] ``(xmin, xmax, ymin, ymax)``."""
        return (
            self.origin_x,
            self.origin_x + self.width * self.resolution,
            self.origin_y,
            self.origin_y + self.height * self.resolution,
        )

    def world_to_cell(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cells of world points.

        Parameters
        ----------
        xy : (..., 2) array [m], world frame.

        Returns
        -------
        rc : (..., 2) int64 ``(row, col)``, clipped into the grid.
        inside : (...,) bool, False where the point lies outside the grid (``rc`` is then clipped).
        """
        xy = np.asarray(xy, dtype=np.float64)
        col = np.floor((xy[..., 0] - self.origin_x) / self.resolution).astype(np.int64)
        row = np.floor((xy[..., 1] - self.origin_y) / self.resolution).astype(np.int64)
        inside = (col >= 0) & (col < self.width) & (row >= 0) & (row < self.height)
        rc = np.stack([np.clip(row, 0, self.height - 1), np.clip(col, 0, self.width - 1)], axis=-1)
        return rc, inside

    def flat_cells(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Flat indices of the cells of world points given as coordinate arrays (no stacking).

        Parameters
        ----------
        x, y : (...,) float64 [m], world frame.

        Returns
        -------
        cells : (k,) int64 ``row * width + col`` of the points inside the grid, in order.
        inside : (...,) bool, which points those are (the same cells as ``world_to_cell``).
        """
        col = np.floor((x - self.origin_x) / self.resolution)
        row = np.floor((y - self.origin_y) / self.resolution)
        inside = (col >= 0) & (col < self.width) & (row >= 0) & (row < self.height)
        return (row[inside] * self.width + col[inside]).astype(np.int64), inside

    def cell_to_world(self, rc: np.ndarray) -> np.ndarray:
        """(..., 2) ``(row, col)`` -> (..., 2) [m] world centres of those cells."""
        rc = np.asarray(rc, dtype=np.float64)
        x = self.origin_x + (rc[..., 1] + 0.5) * self.resolution
        y = self.origin_y + (rc[..., 0] + 0.5) * self.resolution
        return np.stack([x, y], axis=-1)

    def cell_centers(self) -> tuple[np.ndarray, np.ndarray]:
        """(width,) x and (height,) y [m] of the cell centres."""
        xs = self.origin_x + (np.arange(self.width) + 0.5) * self.resolution
        ys = self.origin_y + (np.arange(self.height) + 0.5) * self.resolution
        return xs, ys

    def rect_mask(self, cx: float, cy: float, w: float, h: float) -> np.ndarray:
        """(height, width) bool: cells whose centre lies in the axis-aligned rectangle."""
        xs, ys = self.cell_centers()
        mx = np.abs(xs - cx) <= w / 2.0
        my = np.abs(ys - cy) <= h / 2.0
        return my[:, None] & mx[None, :]

    def contains(self, x: float, y: float) -> bool:
        xmin, xmax, ymin, ymax = self.extent
        return xmin <= x <= xmax and ymin <= y <= ymax

    def coarsened(self, k: int) -> GridSpec:
        """The grid of k x k blocks of this one's cells, from the same corner (a last partial row
        or column of blocks is left out, as ``block_any`` and ``block_all`` leave it)."""
        return GridSpec(self.origin_x, self.origin_y, self.resolution * k, self.width // k,
                        self.height // k)  # fmt: skip

    @staticmethod
    def covering(xmin: float, ymin: float, xmax: float, ymax: float, resolution: float) -> GridSpec:
        """The grid of ``resolution`` whose cells cover the rectangle."""
        w = int(np.ceil((xmax - xmin) / resolution - 1e-9))
        h = int(np.ceil((ymax - ymin) / resolution - 1e-9))
        return GridSpec(float(xmin), float(ymin), float(resolution), max(w, 1), max(h, 1))


def block_any(mask: np.ndarray, k: int) -> np.ndarray:
    """(height // k, width // k) bool: whether any cell of each k x k block of ``mask`` (bool, or
    uint8 with 0 for False) is set; the blocks of ``GridSpec.coarsened(k)``."""
    return _pool(mask, k, cv2.dilate)


def block_all(mask: np.ndarray, k: int) -> np.ndarray:
    """(height // k, width // k) bool: whether every cell of each k x k block of ``mask`` is set."""
    return _pool(mask, k, cv2.erode)


def block_occupancy(occupancy_u8: np.ndarray, k: int, free_u8: int, occupied_u8: int):
    """(blocked, unknown) bool masks over the k x k blocks of a uint8 occupancy grid: a block is
    blocked when any of its cells is at least ``occupied_u8``, unknown when every cell lies strictly
    between ``free_u8`` and ``occupied_u8``."""
    occ = np.ascontiguousarray(occupancy_u8)
    return (
        block_any(occ >= occupied_u8, k),
        block_all((occ > free_u8) & (occ < occupied_u8), k),
    )


def _pool(mask: np.ndarray, k: int, op) -> np.ndarray:
    # a k x k max (min) filter anchored at its corner, read at each block's corner: 0.1 ms against
    # 3.5 ms for numpy's reshape(h, k, w, k).any(axis=(1, 3)) on a 640 x 640 grid (measured once)
    h, w = mask.shape[0] // k, mask.shape[1] // k
    m = np.ascontiguousarray(mask.view(np.uint8) if mask.dtype == bool else mask)
    return op(m, np.ones((k, k), np.uint8), anchor=(0, 0))[: h * k : k, : w * k : k] != 0
