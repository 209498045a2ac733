"""Path distances to fires through the static building: the potential of geodesic shaping.

``GeodesicDistance(occupancy, spec, clearance)`` turns a static occupancy grid into a graph of the
cells where the robot's centre fits, once per map; ``reset(positions)`` runs one Dijkstra per fire
on it (``scipy.sparse.csgraph``), once per episode; ``distance(x, y, fx, fy)`` then looks the path
length up in O(1). ``fireugv.reward`` uses it as the potential of the shaped progress term.

The rules, in order:

1. **Grid.** The occupancy is max-pooled onto a grid of ``cell`` (an obstacle anywhere in a cell
   blocks it). A cell is *free* when its centre is at least ``clearance`` (the robot radius) less
   half a cell from every obstacle (its exact distance on the input grid): a path then hugs the
   obstacles as closely as the robot can, not a cell farther (0.15 m shorter round a wall's end).
2. **Moves.** 16-connected: the 8 neighbours and the knight moves, each allowed when every cell it
   passes through is free (no cutting corners). Path lengths in the open are within 2.7 % of the
   straight line (8-connected: 8.2 %).
3. **Sources.** Each free cell within ``SEED_REACH`` of the fire's centre and in clear line of sight
   of it (no blocked cell on the segment) starts at its straight-line distance to the centre, so
   near the fire the field is Euclidean, and a fire beside a wall (its centre inside the band the
   robot cannot enter) is still reached.
4. **Lookup.** For a point ``p`` in cell ``c``: ``min over the 3 x 3 cells q around c of
   F(q) + |p - q|``, where ``F(q)`` is the path length from ``q``, or for a cell inside an
   obstacle's clearance band (the robot touching a wall) that of the nearest free cell plus the
   way to it. Blocked cells are never used. Points off the grid use the nearest edge cells.
5. **Unreachable.** Where none of those cells connects to the fire (a pocket sealed off from the
   fire's room, or a fire no free cell sees), the straight line.

Values are distances to the fire's centre, like the straight line they replace; the reward
subtracts the fire's radius.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from .grid import GridSpec

SEED_REACH = 1.5  # [m] around a fire's centre: more than its largest radius (0.4 m in maps/train),
#                   the robot's radius and ``types.NAV_REACH`` together
# (dr, dc, the cells a move from (0, 0) passes through besides its two ends); with their reverses
# (-dr, -dc, the cells mirrored), the 16 moves
MOVES = (
    (0, 1, ()), (1, 0, ()),
    (1, 1, ((0, 1), (1, 0))), (1, -1, ((0, -1), (1, 0))),
    (1, 2, ((0, 1), (1, 1))), (2, 1, ((1, 0), (1, 1))),
    (1, -2, ((0, -1), (1, -1))), (2, -1, ((1, 0), (1, -1))),
)  # fmt: skip


class GeodesicDistance:
    """Shortest-path distances from the robot to each fire, around the static obstacles.

    Parameters
    ----------
    occupancy : (spec.height, spec.width) bool
        static obstacles (walls, heat sources, doors that never move).
    spec : GridSpec
        the grid of ``occupancy``.
    clearance : float
        [m] least distance from the robot's centre to an obstacle (the robot radius).
    cell : float
        [m] cell of the distance field, at least the input's (0.1 m: the graph in about 20 ms and
        each fire's field in about 10 ms on the 25 m x 20 m ``l_corridor_b``; its own 0.05 m takes
        four times that).
    """

    def __init__(self, occupancy: np.ndarray, spec: GridSpec, clearance: float, cell: float = 0.1):
        occupancy = np.asarray(occupancy, dtype=bool)
        xmin, xmax, ymin, ymax = spec.extent
        g = self.spec = GridSpec.covering(xmin, ymin, xmax, ymax, max(cell, spec.resolution))
        self.blocked = _max_pool(occupancy, spec, g)  # (H, W) bool on ``self.spec``
        self.free = (_clearance(occupancy, spec, g) >= clearance - g.resolution / 2) & ~self.blocked
        self._graph = _graph(self.free, g.resolution)
        # rule 4: each cell's nearest free cell (itself when free) and the way there [m]
        far, (rr, cc) = ndimage.distance_transform_edt(~self.free, return_indices=True)
        self._snap = (rr * g.width + cc).ravel()
        self._snap_m = far.ravel() * g.resolution
        self._xs, self._ys = g.cell_centers()
        self._fields: dict[tuple[float, float], np.ndarray] = {}

    def reset(self, positions: np.ndarray) -> None:
        """Compute the field of each fire of the episode: ``positions`` (n, 2) [m], world frame."""
        positions = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
        self._fields = {}
        for (fx, fy), field in zip(positions, self._solve(positions)):
            self._fields[(float(fx), float(fy))] = field

    def field(self, fx: float, fy: float) -> np.ndarray:
        """(H, W) [m] path length from each cell of ``self.spec`` to the fire at ``(fx, fy)``: the
        cell's own path for free cells, rule 4's nearest free cell plus the way to it in clearance
        bands, inf in blocked cells and where no path connects (rule 5's straight line is not used)."""
        key = (float(fx), float(fy))
        if key not in self._fields:
            self._fields[key] = self._solve(np.array([key]))[0]
        return self._fields[key]

    def distance(self, x: float, y: float, fx: float, fy: float) -> float:
        """[m] path length from ``(x, y)`` to the centre of the fire at ``(fx, fy)`` (world frame).

        A fire not given to ``reset`` gets its field computed on first use.
        """
        field = self.field(fx, fy)
        g = self.spec
        col = min(max(math.floor((x - g.origin_x) / g.resolution), 0), g.width - 1)
        row = min(max(math.floor((y - g.origin_y) / g.resolution), 0), g.height - 1)
        r0, c0 = max(row - 1, 0), max(col - 1, 0)
        block = field[r0 : row + 2, c0 : col + 2]
        way = np.hypot(self._xs[None, c0 : col + 2] - x, self._ys[r0 : row + 2, None] - y)
        best = float(np.min(block + way))
        return best if math.isfinite(best) else math.hypot(x - fx, y - fy)

    # ------------------------------------------------------------------ pieces
    def _solve(self, positions: np.ndarray) -> np.ndarray:
        """(n, H, W) float64 fields ``F`` (rule 4) of the fires at ``positions`` (n, 2) [m]."""
        n_cells, g = self.free.size, self.spec
        seeds = [self._seeds(fx, fy) for fx, fy in positions]
        # one source node per fire, after the cells, with an edge to each of its seed cells
        g0 = self._graph
        sizes = np.array([len(cells) for cells, _ in seeds], dtype=np.int64)
        indptr = np.concatenate([g0.indptr, g0.nnz + np.cumsum(sizes)])
        indices = np.concatenate([g0.indices] + [cells for cells, _ in seeds])
        data = np.concatenate([g0.data] + [d for _, d in seeds])
        n = n_cells + len(seeds)
        graph = csr_matrix((data, indices, indptr), shape=(n, n))
        paths = dijkstra(graph, directed=True, indices=np.arange(n_cells, n))[:, :n_cells]
        fields = paths[:, self._snap] + self._snap_m
        fields[:, self.blocked.ravel()] = np.inf
        return fields.reshape(len(seeds), g.height, g.width)

    def _seeds(self, fx: float, fy: float) -> tuple[np.ndarray, np.ndarray]:
        """Rule 3: (k,) flat indices of a fire's source cells and (k,) their distances [m]."""
        g = self.spec
        xs, ys = self._xs, self._ys
        near = (np.abs(xs - fx) <= SEED_REACH)[None, :] & (np.abs(ys - fy) <= SEED_REACH)[:, None]
        rows, cols = np.nonzero(near & self.free)
        d = np.hypot(xs[cols] - fx, ys[rows] - fy)
        rows, cols, d = rows[d <= SEED_REACH], cols[d <= SEED_REACH], d[d <= SEED_REACH]
        # line of sight: sample each segment every half cell; the fire's centre may be off the grid
        t = np.linspace(0.0, 1.0, int(math.ceil(2 * SEED_REACH / g.resolution)) + 1)
        px = fx + t[None, :] * (xs[cols] - fx)[:, None]
        py = fy + t[None, :] * (ys[rows] - fy)[:, None]
        rc, inside = g.world_to_cell(np.stack([px, py], axis=-1))
        seen = ~(self.blocked[rc[..., 0], rc[..., 1]] & inside).any(axis=1)
        rows, cols, d = rows[seen], cols[seen], d[seen]
        return rows * g.width + cols, np.maximum(d, 1e-9)  # an explicit 0 would be no edge


def _graph(free: np.ndarray, resolution: float) -> csr_matrix:
    """The (H*W, H*W) symmetric graph of rule 2 over the free cells, edge weights in metres."""
    h, w = free.shape
    moves = [(dr, dc, via) for dr, dc, via in MOVES]
    moves += [(-dr, -dc, [(-vr, -vc) for vr, vc in via]) for dr, dc, via in MOVES]
    ok = np.empty((h, w, len(moves)), dtype=bool)  # ok[r, c, k]: move k from cell (r, c) allowed
    for k, (dr, dc, via) in enumerate(moves):
        ok[..., k] = free & _shift(free, dr, dc)
        for vr, vc in via:
            ok[..., k] &= _shift(free, vr, vc)
    step = np.array([dr * w + dc for dr, dc, _ in moves])
    length = np.array([math.hypot(dr, dc) * resolution for dr, dc, _ in moves])
    target = np.arange(h * w).reshape(h, w, 1) + step
    # row-major order groups each cell's moves: the CSR arrays directly, no sort
    indptr = np.concatenate([[0], np.cumsum(ok.reshape(h * w, -1).sum(axis=1))])
    weights = np.broadcast_to(length, ok.shape)[ok]
    return csr_matrix((weights, target[ok], indptr), shape=(h * w, h * w))


def _shift(a: np.ndarray, dr: int, dc: int) -> np.ndarray:
    """``out[r, c] = a[r + dr, c + dc]``, False where that falls off the array."""
    h, w = a.shape
    out = np.zeros_like(a)
    out[max(-dr, 0) : h - max(dr, 0), max(-dc, 0) : w - max(dc, 0)] = a[
        max(dr, 0) : h + min(dr, 0), max(dc, 0) : w + min(dc, 0)
    ]
    return out


def _clearance(occupancy: np.ndarray, fine: GridSpec, coarse: GridSpec) -> np.ndarray:
    """[m] distance from each coarse cell's centre to the nearest blocked fine cell, interpolated
    from the exact distance transform of the fine grid (``inf`` when nothing is blocked)."""
    if not occupancy.any():
        return np.full(coarse.shape, np.inf)
    dist = cv2.distanceTransform((~occupancy).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    xs, ys = coarse.cell_centers()
    cols = (xs - fine.origin_x) / fine.resolution - 0.5
    rows = (ys - fine.origin_y) / fine.resolution - 0.5
    at = np.meshgrid(rows, cols, indexing="ij")
    return ndimage.map_coordinates(dist, at, order=1, mode="nearest") * fine.resolution


def _max_pool(occupancy: np.ndarray, fine: GridSpec, coarse: GridSpec) -> np.ndarray:
    """A coarse cell is blocked when the centre of any blocked fine cell falls in it."""
    rows, cols = np.nonzero(occupancy)
    rc, inside = coarse.world_to_cell(fine.cell_to_world(np.stack([rows, cols], axis=1)))
    out = np.zeros(coarse.shape, dtype=bool)
    out[rc[inside, 0], rc[inside, 1]] = True
    return out
