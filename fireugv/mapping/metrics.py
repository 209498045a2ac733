"""How good the SLAM is, against ground truth (for benchmarks and tests only).

Trajectory error in the start-anchored map frame (ATE, RPE: Sturm et al., "A benchmark for the
evaluation of RGB-D SLAM systems", IROS 2012, with the start as the only alignment), and the agreement
of an occupancy grid with the true occupancy: an IoU of occupied cells that forgives one cell of
misplacement either way, and the plain accuracy of the cells the robot has seen.
"""

from __future__ import annotations

import cv2
import numpy as np

from ..geometry import Pose2, wrap_angle
from ..grid import GridSpec

_NEIGHBOURS = np.ones((3, 3), np.uint8)


def ate_rmse(est_xyyaw: np.ndarray, true_xyyaw: np.ndarray) -> float:
    """[m] RMSE of position between (N, 3) estimated and true poses, both in the start-anchored frame."""
    d = np.asarray(est_xyyaw)[:, :2] - np.asarray(true_xyyaw)[:, :2]
    return float(np.sqrt(np.mean(np.sum(d**2, axis=1))))


def _relative(p: np.ndarray) -> np.ndarray:
    """(N-1, 3) motion from each pose of (N, 3) ``p`` to the next, in the earlier pose's frame."""
    d = p[1:, :2] - p[:-1, :2]
    c, s = np.cos(p[:-1, 2]), np.sin(p[:-1, 2])
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1],
                     wrap_angle(p[1:, 2] - p[:-1, 2])], axis=1)  # fmt: skip


def rpe_rmse(est_xyyaw: np.ndarray, true_xyyaw: np.ndarray) -> tuple[float, float]:
    """Per-step relative pose error: RMSE of translation [m] and of rotation [rad]."""
    e, t = _relative(np.asarray(est_xyyaw)), _relative(np.asarray(true_xyyaw))
    # error = true_rel^-1 * est_rel
    d = e[:, :2] - t[:, :2]
    c, s = np.cos(t[:, 2]), np.sin(t[:, 2])
    ex, ey = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
    eyaw = wrap_angle(e[:, 2] - t[:, 2])
    return float(np.sqrt(np.mean(ex**2 + ey**2))), float(np.sqrt(np.mean(eyaw**2)))


def true_occupancy_on(
    spec: GridSpec, start: Pose2, occupancy: np.ndarray, world_grid: GridSpec, sub: int = 4
) -> np.ndarray:
    """(H, W) bool on ``spec`` (the start-anchored map frame): cells any part of which is occupied
    in ``occupancy`` (on ``world_grid``, the world frame), the robot's true start pose ``start``
    relating the two. Each cell is probed at ``sub`` x ``sub`` points."""
    out = np.zeros(spec.shape, dtype=bool)
    xmin, xmax, ymin, ymax = world_grid.extent
    corners = start.inverse().transform([[xmin, ymin], [xmin, ymax], [xmax, ymin], [xmax, ymax]])
    (r0, c0), _ = spec.world_to_cell(corners.min(axis=0))
    (r1, c1), _ = spec.world_to_cell(corners.max(axis=0))
    xs, ys = spec.cell_centers()
    off = ((np.arange(sub) + 0.5) / sub - 0.5) * spec.resolution
    px = (xs[c0 : c1 + 1, None] + off[None, :]).reshape(-1)
    py = (ys[r0 : r1 + 1, None] + off[None, :]).reshape(-1)
    gx, gy = np.meshgrid(px, py)
    pts = start.transform(np.stack([gx.ravel(), gy.ravel()], axis=1))
    rc, inside = world_grid.world_to_cell(pts)
    hit = (occupancy[rc[:, 0], rc[:, 1]] & inside).reshape(r1 - r0 + 1, sub, c1 - c0 + 1, sub)
    out[r0 : r1 + 1, c0 : c1 + 1] = hit.any(axis=(1, 3))
    return out


def _grow(mask: np.ndarray) -> np.ndarray:
    return cv2.dilate(mask.astype(np.uint8), _NEIGHBOURS).astype(bool)


def map_agreement(occupied: np.ndarray, known: np.ndarray, truth: np.ndarray) -> dict[str, float]:
    """Agreement of a mapped grid with the truth on the same grid, (H, W) bool each.

    ``precision``: mapped occupied cells within one cell of a true occupied cell; ``recall``: true
    occupied cells within one cell of what the robot saw (so unexplored rooms do not count) that have
    a mapped occupied cell within one cell; ``iou`` = P R / (P + R - P R), the IoU those matches give;
    ``accuracy``: share of seen cells whose occupied / free state equals the truth's.
    """
    observable = truth & _grow(known)
    n_mapped, n_true = int(occupied.sum()), int(observable.sum())
    p = float((occupied & _grow(truth)).sum() / n_mapped) if n_mapped else 0.0
    r = float((observable & _grow(occupied)).sum() / n_true) if n_true else 0.0
    iou = p * r / (p + r - p * r) if p > 0 and r > 0 else 0.0
    acc = float((occupied == truth)[known].mean()) if known.any() else 0.0
    return {"iou": iou, "precision": p, "recall": r, "accuracy": acc,
            "occupied_cells": n_mapped, "known_cells": int(known.sum())}  # fmt: skip
