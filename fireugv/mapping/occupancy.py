"""The log-odds occupancy grid, updated by casting each LiDAR beam from the estimated pose.

Per scan, every cell a beam crosses gets ``l_free`` once (however many beams cross it) and every cell
a beam ends in gets ``l_occ`` instead (a hit outweighs a pass in the same scan); a beam with no return
(``inf``) clears its whole length and marks nothing; a dropout (NaN) is ignored. Log-odds stay in
``[l_min, l_max]``, so a cart that drives off or a door that opens is cleared by a few later scans
that see through where it was (Moravec and Elfes, "High resolution maps from wide angle sonar", 1985;
the clamping of Yguel et al. 2007 / OctoMap). Everything is one vectorised pass per scan.
"""

from __future__ import annotations

import numpy as np

from ..config import MappingConfig
from ..geometry import Pose2
from ..grid import GridSpec
from ..types import LidarScan

UNKNOWN_U8 = 128


class OccupancyGrid:
    """A square log-odds grid of side ``cfg.size`` [m] and cell ``cfg.cell`` [m], centred on the map
    frame's origin (the robot's start pose).

    Attributes
    ----------
    spec : the grid's ``GridSpec`` (map frame).
    log_odds : (H, W) float32, 0 where nothing was seen.
    seen : (H, W) bool, True where at least one beam passed or ended.
    new_cells : int, how many cells the last ``update`` saw for the first time.
    """

    def __init__(self, cfg: MappingConfig):
        self.cfg = cfg
        n = int(round(cfg.size / cfg.cell))
        self.spec = GridSpec(-n * cfg.cell / 2, -n * cfg.cell / 2, cfg.cell, n, n)
        # [m] spacing of the samples along a beam. One per cell is 20 % faster (and occupied IoU
        # 0.958 vs 0.953 in bench_slam on train/val) but skips cells a beam crosses diagonally:
        # holes in the free space around a robot at rest
        self._step = cfg.cell / 2
        self.reset()

    def reset(self) -> None:
        self.log_odds = np.zeros(self.spec.shape, dtype=np.float32)
        self.seen = np.zeros(self.spec.shape, dtype=bool)
        self.new_cells = 0  # cells the last scan saw for the first time
        self._u8 = np.full(self.spec.shape, UNKNOWN_U8, dtype=np.uint8)

    def update(self, scan: LidarScan, pose: Pose2) -> None:
        """Fold one scan taken at ``pose`` (map frame) into the grid."""
        c = self.cfg
        r = scan.ranges_m.astype(np.float64)
        hit = np.isfinite(r)
        clear = np.where(hit, r - c.cell / 2, np.where(np.isnan(r), 0.0, scan.max_range))
        heading = pose.yaw + scan.angles_rad.astype(np.float64)
        ux, uy = np.cos(heading), np.sin(heading)

        # free: samples (k + 1/2) * step along every beam, up to half a cell short of its end
        n = np.maximum(np.ceil(clear / self._step - 0.5), 0).astype(np.int64)
        beam = np.repeat(np.arange(len(r)), n)
        t = (np.arange(len(beam)) - np.repeat(np.cumsum(n) - n, n) + 0.5) * self._step
        free, _ = self.spec.flat_cells(pose.x + t * ux[beam], pose.y + t * uy[beam])
        # consecutive samples of a beam mostly share a cell: keep one of each run (a repeated
        # index is written once with the same value anyway, so this changes no result)
        if len(free) > 1:
            free = free[np.concatenate(([True], free[1:] != free[:-1]))]
        ends, _ = self.spec.flat_cells(pose.x + r[hit] * ux[hit], pose.y + r[hit] * uy[hit])

        lo = self.log_odds.reshape(-1)
        # a repeated index is written once with the same value: each cell is updated once per scan
        lo_ends = np.clip(lo[ends] + np.float32(c.l_occ), c.l_min, c.l_max)
        lo_free = np.clip(lo[free] + np.float32(c.l_free), c.l_min, c.l_max)
        lo[free] = lo_free
        lo[ends] = lo_ends  # a hit outweighs a pass
        seen = self.seen.reshape(-1)
        fresh = np.concatenate([free[~seen[free]], ends[~seen[ends]]])
        self.new_cells = len(np.unique(fresh)) if len(fresh) else 0
        seen[free] = True
        seen[ends] = True
        u8 = self._u8.reshape(-1)  # kept cell by cell: reading it every step costs nothing
        u8[free] = self._to_u8(lo_free)
        u8[ends] = self._to_u8(lo_ends)

    def rebuild(self, scan_poses) -> None:
        """Draw the grid afresh from ``(scan, pose)`` pairs (after a pose graph moved past poses)."""
        self.reset()
        for scan, pose in scan_poses:
            self.update(scan, pose)
        self.new_cells = 0

    # ------------------------------------------------------------------ reading the belief
    def probability(self) -> np.ndarray:
        """(H, W) float32 occupancy probability (0.5 where unknown)."""
        return (1.0 / (1.0 + np.exp(-self.log_odds))).astype(np.float32)

    def occupied(self) -> np.ndarray:
        """(H, W) bool: more likely occupied than free."""
        return self.log_odds > 0

    def free(self) -> np.ndarray:
        """(H, W) bool: seen and more likely free than occupied."""
        return self.seen & (self.log_odds < 0)

    def known(self) -> np.ndarray:
        """(H, W) bool: seen by at least one beam."""
        return self.seen.copy()

    def _to_u8(self, lo: np.ndarray) -> np.ndarray:
        c = self.cfg
        u = np.where(
            lo >= 0,
            UNKNOWN_U8 + (255 - UNKNOWN_U8) * (lo / c.l_max),
            UNKNOWN_U8 * (1.0 - lo / c.l_min),
        )
        return np.clip(np.rint(u), 0, 255).astype(np.uint8)

    def as_uint8(self) -> np.ndarray:
        """(H, W) uint8 for storage: 0 = surely free (``l_min``), 128 = unknown (or even odds),
        255 = surely occupied (``l_max``), linear in log-odds on each side.

        Maintained incrementally in ``update`` (a full-grid conversion cost 2.6 ms per step on the
        64 m grid): a read-only view, do not write to it.
        """
        return self._u8
