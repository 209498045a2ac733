"""A coarse 2D smoke density field: emitted by fires, diffusing, drifting and decaying; walls block it.

Density is dimensionless; a camera's optical depth along a ray is ``extinction * integral(density ds)``
(``SmokeConfig.extinction_rgb`` / ``extinction_thermal`` [1/m]).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ..config import SmokeConfig
from ..grid import GridSpec
from .mapfile import SmokeSpec


class SmokeField:
    """Smoke density over the map on a coarse ``GridSpec``.

    Parameters
    ----------
    grid : the coarse smoke grid (``SmokeConfig.cell``).
    walls : (H, W) bool on ``grid``: cells that hold no smoke and block its flow.
    spec : the map's smoke layer (emission, diffusion, drift, decay).
    cfg : global smoke settings (``level`` scales emission; 0 turns smoke off).
    """

    def __init__(self, grid: GridSpec, walls: np.ndarray, spec: SmokeSpec, cfg: SmokeConfig):
        self.grid, self.spec, self.cfg = grid, spec, cfg
        self.open = (~np.asarray(walls, dtype=bool)).astype(np.float32)
        # No-flux Laplacian: smoke flows only between two open cells. Wall cells hold no smoke, so
        # the 4-neighbour sum of density counts open neighbours only; ``_n_open`` balances it.
        self._cross = np.float32([[0, 1, 0], [1, 0, 1], [0, 1, 0]])
        self._n_open = self._neighbour_sum(self.open)
        self.density = np.zeros(grid.shape, dtype=np.float32)

    def reset(self) -> None:
        self.density.fill(0.0)

    def step(self, dt: float, sources: np.ndarray, strength: np.ndarray) -> None:
        """Advance ``dt`` [s]; ``sources`` (n, 2) [m] emit ``strength`` (n,) [-] (fire intensity)."""
        res, s = self.grid.resolution, self.spec
        rate = s.emission * self.cfg.level
        if rate <= 0 and not self.density.any():
            return
        if len(strength) and rate > 0:
            rc, inside = self.grid.world_to_cell(sources)
            amount = (rate * dt * np.asarray(strength, dtype=np.float32))[inside]
            np.add.at(self.density, (rc[inside, 0], rc[inside, 1]), amount)
        if s.diffusion > 0:
            k = s.diffusion * dt / res**2
            n_sub = max(1, math.ceil(k / 0.2))
            for _ in range(n_sub):
                self._diffuse(k / n_sub)
        vx, vy = s.drift
        if vx or vy:
            shift = np.float32([[1, 0, vx * dt / res], [0, 1, vy * dt / res]])
            self.density = cv2.warpAffine(
                self.density, shift, self.density.shape[::-1], flags=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_CONSTANT, borderValue=0.0,
            ) * self.open  # fmt: skip
        self.density *= np.float32(math.exp(-s.decay * dt))
        np.minimum(self.density, self.cfg.max_density, out=self.density)

    def _neighbour_sum(self, a: np.ndarray) -> np.ndarray:
        return cv2.filter2D(a, -1, self._cross, borderType=cv2.BORDER_CONSTANT)

    def _diffuse(self, k: float) -> None:
        d = self.density
        flow = self._neighbour_sum(d) - d * self._n_open
        self.density = d + np.float32(k) * flow * self.open

    def column_density(
        self, x: float, y: float, angles: np.ndarray, max_dist: float, ds: float
    ) -> np.ndarray:
        """Cumulative density integral along rays, for optical depth lookups.

        Parameters
        ----------
        x, y : [m] ray origin, world frame.
        angles : (n,) [rad] ray directions, world frame.
        max_dist, ds : [m] length of the rays and sample spacing.

        Returns
        -------
        (n, S) float32 [m]: ``integral_0^{(j+1) ds} density`` for sample ``j``.
        """
        dist = (np.arange(int(math.ceil(max_dist / ds))) + 0.5) * ds
        px, py = x + np.cos(angles)[:, None] * dist, y + np.sin(angles)[:, None] * dist
        cells, inside = self.grid.flat_cells(px, py)
        vals = np.zeros(inside.shape, dtype=np.float32)
        vals[inside] = self.density.reshape(-1)[cells]
        return np.cumsum(vals, axis=1, dtype=np.float32) * np.float32(ds)

    def at(self, xy: np.ndarray) -> np.ndarray:
        """Density at world points (..., 2); 0 outside the map."""
        rc, inside = self.grid.world_to_cell(xy)
        return np.where(inside, self.density[rc[..., 0], rc[..., 1]], 0.0)
