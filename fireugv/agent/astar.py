"""Shortest paths on a grid: the planners' search, apart from any policy.

``astar``: A* (Dijkstra without a target) from a start cell to the nearest cell of a goal mask,
8-connected, unknown cells at a cost (the paper's baseline plans with it). ``distance_field``: one
Dijkstra from a start over a grid of per-cell costs (``scipy.sparse.csgraph``), giving the path
length to every cell and the way back from each (``path_to``): one search answers every goal the
viewpoint searcher scores.
"""

from __future__ import annotations

import functools
import heapq
import math

import cv2
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

SQRT2 = math.sqrt(2.0)
# (dr, dc, length) of the 8-connected moves, one of each pair (the graph is undirected)
MOVES = ((0, 1, 1.0), (1, 0, 1.0), (1, 1, SQRT2), (1, -1, SQRT2))


def distance_field(cost: np.ndarray, start: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Path lengths from ``start`` over a grid of per-cell costs, and each cell's predecessor.

    Parameters
    ----------
    cost : (H, W) float, [-] multiplier of a move's length into and out of a cell (a move costs its
        length [cells] times the mean of its two cells' costs); ``inf`` where the cell is blocked.
    start : (row, col); it is passable whatever ``cost`` says there.

    Returns
    -------
    dist : (H, W) float64 [cells] path length from ``start`` (``inf`` where unreachable).
    pred : (H, W) int64 flat index of the previous cell on the shortest path (-9999 for none).
    """
    h, w = cost.shape
    cost = cost.astype(np.float64, copy=True)
    cost[start] = min(cost[start], 1.0)
    indices, indptr, order, (a, b), length = _grid_graph(h, w)
    flat = cost.reshape(-1)
    data = (length * 0.5 * (flat[a] + flat[b]))[order]  # inf into or out of a blocked cell
    graph = csr_matrix((data, indices, indptr), shape=(h * w, h * w))
    dist, pred = dijkstra(graph, directed=False, indices=start[0] * w + start[1],
                          return_predecessors=True)  # fmt: skip
    return dist.reshape(h, w), pred.reshape(h, w)


@functools.lru_cache(maxsize=16)
def _grid_graph(h: int, w: int):
    """The 8-connected grid's edges (one per pair) as CSR structure: (indices, indptr, order of the
    edges in it, (from, to) flat cells of each edge, each edge's length [cells]); the weights change
    per call, the structure only with the grid's shape."""
    idx = np.arange(h * w).reshape(h, w)
    src, dst, length = [], [], []
    for dr, dc, step in MOVES:
        r1, c0, c1 = h - dr, max(0, -dc), w - max(0, dc)
        src.append(idx[0:r1, c0:c1].reshape(-1))
        dst.append(idx[dr : r1 + dr, c0 + dc : c1 + dc].reshape(-1))
        length.append(np.full(src[-1].shape, step))
    a, b = np.concatenate(src), np.concatenate(dst)
    edge = csr_matrix((np.arange(1, len(a) + 1, dtype=np.float64), (a, b)), shape=(h * w, h * w))
    return edge.indices, edge.indptr, edge.data.astype(np.int64) - 1, (a, b), np.concatenate(length)


def path_to(
    pred: np.ndarray, start: tuple[int, int], goal: tuple[int, int]
) -> list[tuple[int, int]]:
    """The cells from ``start`` to ``goal`` along ``distance_field``'s predecessors, both ends
    included; [] when ``goal`` is unreachable."""
    w = pred.shape[1]
    out, cur, first = [tuple(goal)], goal[0] * w + goal[1], start[0] * w + start[1]
    while cur != first:
        cur = int(pred.flat[cur])
        if cur < 0:
            return []
        out.append((cur // w, cur % w))
    return out[::-1]


def astar(blocked: np.ndarray, unknown: np.ndarray, start, goal_mask: np.ndarray, target=None,
          unknown_cost: float = 2.0, cost: np.ndarray | None = None) -> list[tuple[int, int]]:  # fmt: skip
    """Shortest 8-connected path from ``start`` to any cell of ``goal_mask``.

    With a ``target`` cell the octile distance to it is the heuristic (A*); without, the search is
    Dijkstra (nearest goal cell by path). Unknown cells cost ``unknown_cost`` per step, or each
    cell what ``cost`` (H, W, every value >= 1) says. Returns the cells from start to goal, or []
    when no goal is reachable.

    Whether one is reachable is settled first, by the 8-connected component of ``start`` among the
    unblocked cells (``cv2.connectedComponents``, milliseconds): the search alone learns it only by
    expanding every cell it can reach. A fire behind cells the map has closed off, with gaps in
    the map's outer walls, made that the whole 640 x 640 planning grid, tens of seconds in Python,
    again at every step (an empty path replans): a training run's demonstration episode stalled
    on it for minutes. The path is the search's own, unchanged.
    """
    if not goal_mask.any():
        return []
    free = (blocked == 0).astype(np.uint8)
    free[start] = 1  # the search leaves its start whatever the grid says there
    _, labels = cv2.connectedComponents(free, connectivity=8)
    if not (labels[goal_mask] == labels[start]).any():
        return []
    if cost is None:
        cost = np.where(unknown, unknown_cost, 1.0)
    return _search(blocked, cost, start, goal_mask, target)


def _search(blocked, cost, start, goal_mask, target) -> list[tuple[int, int]]:
    """``astar``'s search proper: A* (Dijkstra without a target) over the grid."""
    h, w = blocked.shape
    tr, tc = target if target is not None else (0, 0)

    def heur(r, c):
        if target is None:
            return 0.0
        dr, dc = abs(r - tr), abs(c - tc)
        return max(dr, dc) + (SQRT2 - 1.0) * min(dr, dc)

    g = np.full((h, w), np.inf)
    parent = -np.ones((h, w), dtype=np.int64)
    sr, sc = start
    g[sr, sc] = 0.0
    heap = [(heur(sr, sc), 0.0, sr, sc)]
    steps = ((1, 0, 1.0), (-1, 0, 1.0), (0, 1, 1.0), (0, -1, 1.0),
             (1, 1, SQRT2), (1, -1, SQRT2), (-1, 1, SQRT2), (-1, -1, SQRT2))  # fmt: skip
    while heap:
        _, gc_, r, c = heapq.heappop(heap)
        if gc_ > g[r, c]:
            continue
        if goal_mask[r, c]:
            out = [(r, c)]
            while parent[out[-1]] >= 0:
                p = int(parent[out[-1]])
                out.append((p // w, p % w))
            return out[::-1]
        for dr, dc, step in steps:
            nr, nc = r + dr, c + dc
            if 0 <= nr < h and 0 <= nc < w and not blocked[nr, nc]:
                ng = gc_ + step * cost[nr, nc]
                if ng < g[nr, nc]:
                    g[nr, nc] = ng
                    parent[nr, nc] = r * w + c
                    heapq.heappush(heap, (ng + heur(nr, nc), ng, nr, nc))
    return []
