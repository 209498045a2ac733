"""How good the SLAM is, against ground truth (for benchmarks and tests only).

Trajectory error in the start-anchored map frame (ATE, RPE: Sturm et al., "A benchmark for the
evaluation of RGB-D SLAM systems", IROS 2012, with the start as the only alignment), and the agreement
of an occupancy grid with the true occupancy: an IoU of occupied cells that forgives one cell of
misplacement either way, and the plain accuracy of the cells the robot has seen.

Relations (Kümmerle et al., "On measuring the accuracy of SLAM algorithms", Autonomous Robots 2009):
the true relative motion between pairs of stamped poses, the published 2D benchmarks' ground truth,
read and written in their ``t1 t2 x y z roll pitch yaw`` files; ``relation_error`` scores an
estimated trajectory on them, independent of the frame it is in.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from ..errors import LogFormatError
from ..geometry import Pose2, relative_pose, wrap_angle
from ..grid import GridSpec

_NEIGHBOURS = np.ones((3, 3), np.uint8)


def ate_rmse(est_xyyaw: np.ndarray, true_xyyaw: np.ndarray) -> float:
    """[m] RMSE of position between (N, 3) estimated and true poses, both in the start-anchored frame."""
    d = np.asarray(est_xyyaw)[:, :2] - np.asarray(true_xyyaw)[:, :2]
    return float(np.sqrt(np.mean(np.sum(d**2, axis=1))))


def _relative(p: np.ndarray) -> np.ndarray:
    """(N-1, 3) motion from each pose of (N, 3) ``p`` to the next, in the earlier pose's frame."""
    return relative_pose(p[:-1], p[1:])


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


# ---------------------------------------------------------------------- relations
_RELATION_LAYOUT = "t1 t2 x y z roll pitch yaw"


def _relation_row(source: Path, number: int, fields: list[str]) -> list[float]:
    """``t1, t2, x, y, yaw`` of one relations line; ``LogFormatError`` naming the line otherwise."""
    if len(fields) != 8:
        raise LogFormatError(source, number, "relation",
                             f"expected 8 fields ({_RELATION_LAYOUT}), got {len(fields)}")  # fmt: skip
    values = []
    for i, token in enumerate(fields):
        try:
            values.append(float(token))
        except ValueError:
            raise LogFormatError(source, number, "relation",
                                 f"expected a number as field {i + 1}, got {token!r}") from None  # fmt: skip
    return [values[0], values[1], values[2], values[3], values[7]]


def read_relations(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """A relations file: ``(stamps (M, 2) [s] t1 t2, rel (M, 3) [m, m, rad] x y yaw)``.

    Each line ``t1 t2 x y z roll pitch yaw`` is the true motion from the pose at t1 to the pose at
    t2 in the t1 pose's frame; z, roll and pitch are dropped; blank and ``#`` lines are skipped.
    Raises ``FileNotFoundError``, or ``LogFormatError`` (a ``ValueError``) naming file and line.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such relations file")
    rows = []
    with path.open() as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if fields and not fields[0].startswith("#"):
                rows.append(_relation_row(path, number, fields))
    table = np.array(rows, dtype=np.float64).reshape(-1, 5)
    return table[:, :2], table[:, 2:]


def write_relations(path: str | Path, stamps, true_xyyaw, pairs) -> Path:
    """Write the relations file of the true motion between poses ``i`` and ``j`` of each of the
    (M, 2) index ``pairs`` (``i < j``) of a trajectory: (N,) ``stamps`` [s], (N, 3) ``true_xyyaw``
    [m, m, rad]. Stamps and motions with 6 decimals; z, roll, pitch 0. Returns ``path``."""
    stamps = np.asarray(stamps, dtype=np.float64)
    true = np.asarray(true_xyyaw, dtype=np.float64)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    if true.shape != (len(stamps), 3):
        raise ValueError(f"write_relations: expected ({len(stamps)}, 3) poses, got {true.shape}")
    i, j = pairs[:, 0], pairs[:, 1]
    if len(pairs) and not ((i >= 0).all() and (i < j).all() and (j < len(stamps)).all()):
        raise ValueError(f"write_relations: pairs: expected 0 <= i < j < {len(stamps)}")
    rel = relative_pose(true[i], true[j])
    zero = np.zeros(len(pairs))
    table = np.stack([stamps[i], stamps[j], rel[:, 0], rel[:, 1], zero, zero, zero, rel[:, 2]], 1)
    path = Path(path)
    np.savetxt(path, table, fmt="%.6f")
    return path


def relation_pairs(
    stamps, min_dt: float, max_dt: float | None = None, every: int = 1
) -> np.ndarray:
    """(M, 2) int64 index pairs ``(i, j)`` of (N,) ascending ``stamps`` [s]: for every ``every``-th
    ``i``, the first ``j`` with ``stamps[j] - stamps[i] >= min_dt`` (and ``<= max_dt`` when given,
    else no pair for that ``i``), both within 1e-9 s. ``min_dt`` > 0. With a short ``min_dt`` they
    score local accuracy, with a long one the drift."""
    stamps = np.asarray(stamps, dtype=np.float64)
    if not min_dt > 0 or every < 1:
        raise ValueError(
            f"relation_pairs: expected min_dt > 0 and every >= 1, got {min_dt}, {every}"
        )
    if (np.diff(stamps) < 0).any():
        raise ValueError("relation_pairs: expected ascending stamps")
    i = np.arange(0, len(stamps), every)
    j = np.searchsorted(stamps, stamps[i] + min_dt - 1e-9, side="left")
    ok = j < len(stamps)
    i, j = i[ok], j[ok]
    if max_dt is not None:
        keep = stamps[j] - stamps[i] <= max_dt + 1e-9
        i, j = i[keep], j[keep]
    return np.stack([i, j], axis=1).astype(np.int64)


def _matching(stamps: np.ndarray, query: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """For each of ``query`` [s], the index of the nearest of ``stamps`` and whether it is within
    ``tol``."""
    order = np.argsort(stamps, kind="stable")
    s = stamps[order]
    hi = np.clip(np.searchsorted(s, query), 0, len(s) - 1)
    lo = np.maximum(hi - 1, 0)
    best = np.where(np.abs(s[lo] - query) <= np.abs(s[hi] - query), lo, hi)
    return order[best], np.abs(s[best] - query) <= tol


def relation_error(stamps, est_xyyaw, rel_stamps, rel, tol: float = 1e-3) -> dict:
    """The error of an estimated trajectory on relations, Kümmerle et al.'s absolute errors.

    For each relation ``(t1, t2, delta_true)`` the estimate's poses at t1 and t2 (its stamp within
    ``tol`` [s]) give ``delta_est = est(t1)^-1 est(t2)``; the error is ``delta_true^-1 delta_est``.
    Returns ``trans_mean_m`` / ``trans_std_m`` (the error's translation length [m]),
    ``rot_mean_deg`` / ``rot_std_deg`` (its |yaw| [deg]), mean and population std over the ``n``
    relations scored; ``skipped`` counts those with a stamp the estimate lacks. Raises
    ``ValueError`` when none can be scored.
    """
    stamps = np.asarray(stamps, dtype=np.float64)
    est = np.asarray(est_xyyaw, dtype=np.float64)
    rel_stamps = np.asarray(rel_stamps, dtype=np.float64).reshape(-1, 2)
    rel = np.asarray(rel, dtype=np.float64).reshape(-1, 3)
    if est.shape != (len(stamps), 3) or len(rel) != len(rel_stamps):
        raise ValueError(f"relation_error: expected ({len(stamps)}, 3) poses and one motion per "
                         f"relation, got {est.shape} and {len(rel)} for {len(rel_stamps)}")  # fmt: skip
    if len(stamps) == 0 or len(rel) == 0:
        raise ValueError("relation_error: expected poses and relations, got none")
    i1, ok1 = _matching(stamps, rel_stamps[:, 0], tol)
    i2, ok2 = _matching(stamps, rel_stamps[:, 1], tol)
    ok = ok1 & ok2
    if not ok.any():
        raise ValueError(f"relation_error: none of the {len(rel)} relations' stamps is in the "
                         f"estimate within {tol} s (its stamps {stamps[0]:.3f} .. {stamps[-1]:.3f})")  # fmt: skip
    err = relative_pose(rel[ok], relative_pose(est[i1[ok]], est[i2[ok]]))
    trans = np.hypot(err[:, 0], err[:, 1])
    rot = np.degrees(np.abs(err[:, 2]))
    return {"trans_mean_m": float(trans.mean()), "trans_std_m": float(trans.std()),
            "rot_mean_deg": float(rot.mean()), "rot_std_deg": float(rot.std()),
            "n": int(ok.sum()), "skipped": int((~ok).sum())}  # fmt: skip
