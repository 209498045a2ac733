"""Camera viewpoints: how much unsearched floor a camera pose would reveal, and which pose to go to.

The camera is narrower than the LiDAR (about 80 deg against 360 deg) and the heat grid learns of a
fire only where the camera looked, so the search's goals are camera poses ``(x, y, heading)``, not
frontier cells: next-best-view planning as in frontier-void search for victims and FUEL/TARE-style
viewpoint tours, cut to one committed goal at a time.

1. **Gain** (``view_gain``). From each candidate position, ``n_rays`` rays round the full circle
   march over the grid in steps of one cell out to ``max_range``; a ray stops at the first
   occluding cell (a wall the LiDAR mapped). Each sample in a target cell (floor still to search)
   before that adds the area it stands for, ``t * dtheta * dt`` at range ``t``, so a ray's sum is
   the target area of its wedge. A heading's gain is the sum over the rays within half the field
   of view of it (a circular box sum), in m^2.
2. **Score** (``best_viewpoint``). ``gain / (path / speed + |turn| / turn_rate + time0)``: floor per
   second, counting the drive there and the turn to the heading. Early floor is worth more than
   late floor under a time limit; ``time0`` keeps a view next to the robot from winning on a speck.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..geometry import wrap_angle
from ..grid import GridSpec

MIN_RANGE = (
    0.5  # [m] the camera (0.45 m up, pitched 8 deg down, 70 deg vertical FOV) sees no closer floor
)


@dataclass(frozen=True)
class Viewpoint:
    """A camera pose to reach: position [m] and heading [rad] in the belief's frame; its gain
    [m^2] of unsearched floor and its score [m^2/s] when it was chosen."""

    x: float
    y: float
    heading: float
    gain: float
    score: float


def view_gain(occluder: np.ndarray, target: np.ndarray, spec: GridSpec, points: np.ndarray,
              max_range: float, fov: float, n_rays: int = 72) -> np.ndarray:  # fmt: skip
    """(k, n_rays) [m^2] target area a camera at each of ``points`` sees when heading along each
    ray's angle (ray j at ``2 pi j / n_rays``, counter-clockwise from +x).

    Parameters
    ----------
    occluder : (H, W) bool over ``spec``, cells the view stops at (walls).
    target : (H, W) bool over ``spec``, cells worth seeing (floor still to search), or float32:
        what seeing each cell is worth per m^2.
    points : (k, 2) [m] camera positions in ``spec``'s frame.
    max_range : [m] farthest floor counted.
    fov : [rad] horizontal field of view.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if not len(points):
        return np.zeros((0, n_rays))
    flat, open_, t, pad = _cast(occluder, spec, points, max_range, n_rays)
    dtheta = 2.0 * math.pi / n_rays
    weight = _pad(np.asarray(target, dtype=np.float32), pad, 0.0).reshape(-1)[flat]
    weight *= open_
    area = np.where(t >= MIN_RANGE, t * dtheta * spec.resolution, 0.0).astype(np.float32)
    per_ray = (weight @ area).astype(np.float64)  # (k, n_rays) [m^2]
    half = max(1, int(round(fov / 2.0 / dtheta)))
    padded = np.concatenate([per_ray[:, -half:], per_ray, per_ray[:, : half + 1]], axis=1)
    csum = np.concatenate([np.zeros((len(points), 1)), np.cumsum(padded, axis=1)], axis=1)
    return csum[:, 2 * half + 1 :][:, :n_rays] - csum[:, :n_rays]


def visible_cells(occluder: np.ndarray, spec: GridSpec, point, heading: float, max_range: float,
                  fov: float, n_rays: int = 72) -> np.ndarray:  # fmt: skip
    """Flat indices (over ``spec``) of the cells a camera at ``point`` heading ``heading`` [rad]
    sees, by ``view_gain``'s ray cast: the cells its gain counted."""
    flat, open_, t, pad = _cast(occluder, spec, np.asarray(point, dtype=np.float64).reshape(1, 2),
                                max_range, n_rays)  # fmt: skip
    angles = np.arange(n_rays) * (2.0 * math.pi / n_rays)
    ahead = np.abs(wrap_angle(angles - heading)) <= fov / 2.0
    keep = open_[0] & ahead[:, None] & (t >= MIN_RANGE)[None, :]
    rows, cols = _unpad(flat[0][keep], occluder.shape, pad)
    return np.unique(rows * occluder.shape[1] + cols)


def clear_lines(occupied: np.ndarray, spec: GridSpec, points, target, own: float, at=None) -> np.ndarray:
    """(n,) bool: whether the straight line from each of ``points`` (n, 2) [m] to ``target`` (x, y)
    crosses no occupied cell of the (H, W) grid over ``spec`` farther than ``own`` [m] from the
    target (the target's own body: a fire's solid base and hot cells). ``occupied`` is a bool grid,
    or with ``at`` a grid whose cells at or above ``at`` are occupied (compared at the samples
    only, not over the whole grid). A fire's line of sight: spraying it, or a goal from which the
    water reaches it. The lines are sampled every half cell over the longest of them (3 m's worth
    at least); samples off the grid do not block."""
    res = spec.resolution
    target = np.asarray(target, dtype=np.float64)
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    longest = float(np.hypot(*(points - target).T).max(initial=0.0))
    u = np.linspace(0.0, 1.0, max(2, int(max(3.0, longest) / (res / 2))))[None, :, None]
    samples = points[:, None, :] + u * (target[None, None, :] - points[:, None, :])
    off_target = np.hypot(*(samples - target).transpose(2, 0, 1)) > own
    rc, inside = spec.world_to_cell(samples)
    hit = occupied[rc[..., 0], rc[..., 1]]
    if at is not None:
        hit = hit >= at
    return ~(hit & inside & off_target).any(axis=1)


def _cast(occluder, spec: GridSpec, points: np.ndarray, max_range: float, n_rays: int):
    """(flat (k, n_rays, s) indices into the grid padded by ``pad`` cells, open (k, n_rays, s)
    bool: before the ray's first occluder, sample ranges t (s,) [m], pad) of rays from the cells of
    ``points``, in steps of one cell. The rays are one template of cell offsets shifted to each
    point's cell, over the grid padded with occluders (off the grid a view stops)."""
    dr, dc, t = _template(spec.resolution, max_range, n_rays)
    pad = int(max(np.abs(dr).max(initial=0), np.abs(dc).max(initial=0))) + 1
    padded = _pad(occluder, pad, True)
    rc, _ = spec.world_to_cell(points)
    pw = occluder.shape[1] + 2 * pad
    base = (rc[:, 0] + pad) * pw + rc[:, 1] + pad  # (k,) flat index in the padded grid
    flat = base[:, None, None] + (dr * pw + dc)[None]
    return flat, ~np.maximum.accumulate(padded.reshape(-1)[flat], axis=2), t, pad


def _unpad(flat: np.ndarray, shape: tuple[int, int], pad: int) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) over a grid of ``shape`` of ``_cast``'s flat indices into it padded by ``pad``."""
    pw = shape[1] + 2 * pad
    return flat // pw - pad, flat % pw - pad


def _pad(grid: np.ndarray, pad: int, value) -> np.ndarray:
    h, w = grid.shape
    out = np.full((h + 2 * pad, w + 2 * pad), value, grid.dtype)
    out[pad : pad + h, pad : pad + w] = grid
    return out


@functools.lru_cache(maxsize=8)
def _template(res: float, max_range: float, n_rays: int):
    """(drow, dcol) (n_rays, s) int64 cell offsets of the ray samples and their ranges t (s,) [m]."""
    angles = np.arange(n_rays) * (2.0 * math.pi / n_rays)
    t = np.arange(res, max_range + 1e-9, res)
    dc = np.floor(0.5 + np.cos(angles)[:, None] * t[None, :] / res).astype(np.int64)
    dr = np.floor(0.5 + np.sin(angles)[:, None] * t[None, :] / res).astype(np.int64)
    return dr, dc, t


def best_viewpoint(gain: np.ndarray, path_m: np.ndarray, arrival_yaw: np.ndarray, speed: float, turn_rate: float, time0: float,
                   min_gain: float) -> tuple[int, int, np.ndarray] | None:  # fmt: skip
    """(candidate, ray, scores) of the best-scoring view, or None when none reveals ``min_gain``.

    ``gain`` (k, n_rays) from ``view_gain``; ``path_m`` (k,) [m] path lengths to the candidates;
    ``arrival_yaw`` (k,) [rad] the robot's heading on arriving (its own heading at its own cell);
    ``scores`` (k, n_rays) [m^2/s] (``-inf`` under ``min_gain``)."""
    if not gain.size:
        return None
    n_rays = gain.shape[1]
    headings = np.arange(n_rays) * (2.0 * math.pi / n_rays)
    turn = np.abs(wrap_angle(headings[None, :] - np.asarray(arrival_yaw)[:, None]))
    time = np.asarray(path_m)[:, None] / speed + turn / turn_rate + time0
    scores = np.where(gain >= min_gain, gain / time, -np.inf)
    k, j = np.unravel_index(int(np.argmax(scores)), scores.shape)
    if not np.isfinite(scores[k, j]):
        return None
    return int(k), int(j), scores
