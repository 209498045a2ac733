"""Where an episode starts: its fires drawn from the map's fire zones, the robot's spawn pose from
its spawn zones or, in the curriculum (``fire.spawn_near_fire``), a short path from a fire.

Fires and spawns keep off the actors' ground (cart loops and door swings) wherever the map leaves
room for that. Every draw comes from the generator the caller passes (``World.rng``'s named
streams), so an episode is fixed by its seed.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import SimConfig
from ..geometry import Pose2
from .mapfile import MapSpec
from .walls import Box, rasterize_boxes

MAX_DRAWS = 200  # rejection-sampling tries for fire and spawn placement
FIRE_GAP = 0.5  # [m] least distance between two fires' edges
# [m] beyond the robot's radius: a near-fire spawn keeps this clear of obstacles
NEAR_SPAWN_MARGIN = 0.15


def actor_exclusion(carts, doors, spec: MapSpec) -> np.ndarray:
    """(H, W) bool on the map grid: the cells where no fire or spawn goes, cart loops (``Cart``)
    and door swings (``Door``)."""
    boxes = []
    for k in carts:
        pts = k._pts
        reach = max(k.spec.length, k.spec.width) + 0.3
        for (x0, y0), (x1, y1) in zip(pts[:-1], pts[1:]):
            boxes.append(Box((x0 + x1) / 2, (y0 + y1) / 2, math.hypot(x1 - x0, y1 - y0) + reach, reach,
                             math.atan2(y1 - y0, x1 - x0)))  # fmt: skip
    for d in doors:
        s = 2.2 * d.spec.width
        boxes.append(Box(d.spec.cx, d.spec.cy, s, s, d.spec.yaw))
    return rasterize_boxes(boxes, spec.grid)


class EpisodeSampler:
    """Draws an episode's fires and the robot's start pose on one map.

    Parameters
    ----------
    spec : the map (its fire zones and masks, spawn zones and mask, grid).
    cfg : simulation settings (``fire``: counts of draws and distances; ``robot.radius``).
    exclusion : (H, W) bool on the map grid, the actors' cells (``actor_exclusion``).
    static_occupancy : (H, W) bool on the map grid, what never moves (``World.static_occupancy``):
        the near-fire spawns' paths go round it.
    """

    def __init__(self, spec: MapSpec, cfg: SimConfig, exclusion: np.ndarray,
                 static_occupancy: np.ndarray):  # fmt: skip
        self.spec, self.cfg = spec, cfg
        self._exclusion, self._static = exclusion, static_occupancy
        self._fire_cells, self._spawn_cells = self._candidate_cells(exclusion)
        self._paths = None  # path lengths round the static building, for near-fire spawns

    def _candidate_cells(self, exclusion: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        """Flat cell indices fires (per zone) and spawns draw from: the map's masks less ``exclusion``
        (kept where that would leave nothing)."""

        def pick(mask):
            cells = np.flatnonzero(mask & ~exclusion)
            return cells if len(cells) else np.flatnonzero(mask)

        return [pick(m) for m in self.spec.fire_masks], pick(self.spec.spawn_mask)

    def fires(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The episode's fires, drawn uniformly from the zones' cells (by area), apart from each
        other: position (n, 2) [m], radius (n,) [m], intensity (n,) [-]."""
        spec = self.spec
        lo, hi = spec.fire_count
        n = int(rng.integers(lo, hi + 1))
        weights = np.array([len(c) for c in self._fire_cells], dtype=np.float64)
        pos, rad, inten = [], [], []
        for _ in range(n):
            zi = int(rng.choice(len(weights), p=weights / weights.sum()))
            zone, cells = spec.fire_zones[zi], self._fire_cells[zi]
            r = float(rng.uniform(*zone.radius))
            for _ in range(MAX_DRAWS):  # rejection keeps the draw uniform over the allowed cells
                xy = self._cell_point(cells, rng)
                if all(np.hypot(*(xy - q)) > qr + r + FIRE_GAP for q, qr in zip(pos, rad)):
                    break
            pos.append(xy)
            rad.append(r)
            inten.append(float(rng.uniform(*zone.intensity)))
        return np.array(pos).reshape(-1, 2), np.array(rad), np.array(inten)

    def _cell_point(self, cells: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """A uniform point in a uniformly drawn cell of ``cells`` (flat indices)."""
        g = self.spec.grid
        rc = np.array(np.unravel_index(cells[int(rng.integers(len(cells)))], g.shape))
        return g.cell_to_world(rc) + rng.uniform(-0.5, 0.5, 2) * g.resolution

    def spawn_pose(
        self, position: np.ndarray, radius: np.ndarray, rng: np.random.Generator
    ) -> Pose2:
        """A spawn cell at least ``min_spawn_distance`` from the edge of every fire (``position``
        (n, 2) [m], ``radius`` (n,) [m]), or the farthest of the draws where none is; heading from
        the spawn zone or uniform."""
        best, best_d = None, -np.inf
        for _ in range(MAX_DRAWS):
            xy = self.spec.grid.cell_to_world(
                np.array(np.unravel_index(self._spawn_cells[int(rng.integers(len(self._spawn_cells)))],
                                          self.spec.grid.shape)))  # fmt: skip
            d = np.min(np.hypot(*(position - xy).T) - radius) if len(radius) else np.inf
            if d > best_d:
                best, best_d = xy, d
            if d >= self.cfg.fire.min_spawn_distance:
                break
        x, y = best
        yaw = float(rng.uniform(-math.pi, math.pi))
        for z in self.spec.spawn_zones:
            if z.yaw is not None and abs(x - z.cx) <= z.w / 2 and abs(y - z.cy) <= z.h / 2:
                yaw = z.yaw
        return Pose2(float(x), float(y), yaw)

    def near_fire_pose(
        self, position: np.ndarray, radius: np.ndarray, rng: np.random.Generator
    ) -> Pose2 | None:
        """The curriculum's spawn: a cell where the robot fits, off the actors' cells, whose path
        length to a random fire's edge is within [min_spawn_distance, spawn_near_distance] and at
        least min_spawn_distance in a straight line from every fire's edge (fires: ``position``
        (n, 2) [m], ``radius`` (n,) [m]); heading uniform. None when no cell qualifies."""
        from ..geodesic import GeodesicDistance

        c = self.cfg.fire
        if not len(radius):
            return None
        if self._paths is None:  # the static building's graph and the actors' cells, once per map
            g = GeodesicDistance(
                self._static, self.spec.grid, self.cfg.robot.radius + NEAR_SPAWN_MARGIN
            )
            xs, ys = g.spec.cell_centers()
            rc, _ = self.spec.grid.world_to_cell(
                np.stack(np.broadcast_arrays(xs[None, :], ys[:, None]), -1)
            )
            self._paths = g, self._exclusion[rc[..., 0], rc[..., 1]], xs, ys
        g, actors, xs, ys = self._paths
        i = int(rng.integers(len(radius)))
        path = g.field(*position[i]) - radius[i]
        edge = np.min(np.hypot(xs[None, :, None] - position[:, 0], ys[:, None, None] - position[:, 1])
                      - radius, axis=-1)  # fmt: skip
        ok = g.free & ~actors & (path >= c.min_spawn_distance) & (path <= c.spawn_near_distance)
        ok &= edge >= c.min_spawn_distance
        cells = np.flatnonzero(ok)
        if not len(cells):
            return None
        r, col = np.unravel_index(cells[int(rng.integers(len(cells)))], ok.shape)
        return Pose2(float(xs[col]), float(ys[r]), float(rng.uniform(-math.pi, math.pi)))

    def start_pose(self, position: np.ndarray, radius: np.ndarray, curriculum: np.random.Generator,
                   near: np.random.Generator, spawn: np.random.Generator) -> Pose2:  # fmt: skip
        """The robot's start among fires ``position`` (n, 2) [m], ``radius`` (n,) [m]: with
        probability ``fire.spawn_near_fire`` (a draw from ``curriculum``) a near-fire spawn (from
        ``near``), else, or where none qualifies, a spawn-zone pose (from ``spawn``)."""
        p_near = self.cfg.fire.spawn_near_fire
        pose = (
            self.near_fire_pose(position, radius, near)
            if p_near > 0 and curriculum.random() < p_near
            else None
        )
        return pose or self.spawn_pose(position, radius, spawn)
