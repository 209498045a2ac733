"""Loop closure for 2D scans: where have I been before, and how does this scan fit there?

Two jobs, each a function of point clouds only (no graph, no estimator):

``ScanContext``  a place descriptor (Kim and Kim, "Scan Context: Egocentric Spatial Descriptor for
                 Place Recognition within 3D Point Cloud Map", IROS 2018), made planar: the cloud's
                 occupancy in polar bins (rings x sectors) round the keyframe. A rotation of the robot
                 is a column shift, so comparing two descriptors over every shift gives both their
                 similarity and the heading between them.
``icp_2d``       point-to-line ICP of a cloud onto a target cloud from an initial guess, with the
                 fitness that decides whether the match is real: the share of points that land within
                 ``inlier_m`` of the target's surface, both ways (the source's points on the target
                 and the target's points, in the overlap, on the source). Two corridors of the same
                 width align well wall to wall but not door to door; one-way fitness would accept them.

The information returned with an ICP match is the point-to-line Hessian of its inliers (Censi 2007),
so a match along a featureless corridor constrains the graph across the corridor and not along it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..geometry import Pose2


def voxel_down(points: np.ndarray, size: float) -> np.ndarray:
    """(k, 2) one point per ``size`` [m] square cell: the first of each cell's points."""
    if len(points) == 0 or size <= 0:
        return points
    keys = np.floor(points / size).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return points[np.sort(first)]


@dataclass(frozen=True)
class ScanContext:
    """Polar occupancy descriptors of planar clouds: ``rings`` annuli out to ``max_range`` [m] and
    ``sectors`` equal angular sectors, counter-clockwise from the keyframe's heading."""

    rings: int = 16
    sectors: int = 60
    max_range: float = 8.0

    def describe(self, points: np.ndarray) -> np.ndarray:
        """(rings, sectors) float32 in {0, 1}: bins holding at least one point of (k, 2) ``points``
        (keyframe frame)."""
        d = np.zeros((self.rings, self.sectors), dtype=np.float32)
        if len(points) == 0:
            return d
        r = np.hypot(points[:, 0], points[:, 1])
        keep = r < self.max_range
        ring = (r[keep] / self.max_range * self.rings).astype(np.int64)
        a = np.arctan2(points[keep, 1], points[keep, 0]) % (2 * math.pi)
        sector = np.minimum((a / (2 * math.pi) * self.sectors).astype(np.int64), self.sectors - 1)
        d[ring, sector] = 1.0
        return d

    def match(self, query: np.ndarray, stored: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Similarity of ``query`` (rings, sectors) to each of ``stored`` (n, rings, sectors), at
        the best column shift: ``(similarity (n,) in [0, 1], yaw (n,) [rad])`` where ``yaw`` is
        the query frame's heading in the stored frame, to the nearest sector (the rotation taking
        the query's cloud onto the stored one's: an ICP's initial guess).

        Similarity is the mean over rings of the cosine between matching rings (Scan Context's
        column-wise score, by rings here: a planar scan's sectors hold one return each), computed
        for every shift at once with an FFT along the sectors.
        """
        return self.match_spectra(query, *self.spectra(stored))

    def spectra(self, descriptors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """What ``match`` compares of (..., rings, sectors) ``descriptors``, once per stored
        descriptor: their FFT along the sectors and each ring's norm."""
        return np.fft.rfft(descriptors, axis=-1), np.linalg.norm(descriptors, axis=-1)

    def match_spectra(self, query: np.ndarray, fs: np.ndarray, norms: np.ndarray):
        """``match`` against stored descriptors given by their ``spectra``: (n, rings, sectors // 2
        + 1) ``fs`` and (n, rings) ``norms``."""
        if len(fs) == 0:
            return np.zeros(0), np.zeros(0)
        fq = np.fft.rfft(query, axis=-1)
        # corr[n, r, k] = sum_s query[r, s] * stored[n, r, s - k]
        corr = np.fft.irfft(fq[None] * np.conj(fs), n=self.sectors, axis=-1)
        norm = np.linalg.norm(query, axis=-1)[None] * norms
        valid = norm > 0
        cos = np.where(valid[..., None], corr / np.maximum(norm, 1e-9)[..., None], 0.0)
        score = cos.sum(axis=1) / np.maximum(valid.sum(axis=1), 1)[:, None]  # (n, shifts)
        shift = np.argmax(score, axis=1)
        yaw = -shift * (2 * math.pi / self.sectors)
        return score[np.arange(len(fs)), shift], (yaw + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class IcpMatch:
    """The result of ``icp_2d``: ``pose`` maps the source cloud's frame into the target's."""

    pose: Pose2
    fitness: float
    """[-] the smaller of the two inlier shares (source on target, target on source, in the overlap)"""
    rmse: float
    """[m] point-to-line RMS error of the source's inliers"""
    inliers: int
    information: np.ndarray
    """(3, 3) point-to-line information of the inliers about a correction of ``pose`` in its own
    frame (``pose * (dx, dy, dyaw)``: the tangent space a pose graph's relative-pose factor uses)"""


def _normals(points: np.ndarray, tree: cKDTree, k: int = 6) -> np.ndarray:
    """(k, 2) unit surface normals of a 2D cloud: the least principal axis of each point's ``k``
    nearest neighbours."""
    _, idx = tree.query(points, k=min(k, len(points)))
    nb = points[idx] - points[idx].mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", nb, nb)
    _, vecs = np.linalg.eigh(cov)
    return vecs[:, :, 0]


def _line_jacobian(p: np.ndarray, n: np.ndarray) -> np.ndarray:
    """(k, 3) derivative of each point-to-line residual ``n . (p - q)`` with respect to a
    correction ``(dx, dy, dyaw)`` applied to the points ``p`` in the target frame, about its origin."""
    return np.stack([n[:, 0], n[:, 1], p[:, 0] * n[:, 1] - p[:, 1] * n[:, 0]], axis=1)


class IcpTarget:
    """A target cloud prepared for ``icp_2d`` once: (m, 2) ``points``, their k-d tree and surface
    normals (a local map that many scans are matched to)."""

    def __init__(self, points: np.ndarray):
        self.points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        self.tree = cKDTree(self.points)
        self.normals = _normals(self.points, self.tree) if len(self.points) >= 10 else None

    def __len__(self) -> int:
        return len(self.points)


def icp_2d(
    source: np.ndarray,
    target: np.ndarray | IcpTarget,
    guess: Pose2,
    iterations: int = 30,
    max_dist: float = 1.0,
    inlier_m: float = 0.1,
    point_std: float = 0.05,
) -> IcpMatch:
    """Align (n, 2) ``source`` onto (m, 2) ``target`` (or a prepared ``IcpTarget``) by
    point-to-line ICP from ``guess`` (the source frame in the target's). The correspondence radius
    shrinks from ``max_dist`` to ``2 * inlier_m`` over the iterations; residuals weigh by a Cauchy
    kernel of scale ``inlier_m``.
    """
    if len(source) < 10 or len(target) < 10:
        return IcpMatch(guess, 0.0, math.inf, 0, np.zeros((3, 3)))
    prepared = target if isinstance(target, IcpTarget) else IcpTarget(target)
    target, tree, normals = prepared.points, prepared.tree, prepared.normals
    pose = guess
    radii = np.geomspace(max_dist, 2 * inlier_m, iterations)
    for radius in radii:
        moved = pose.transform(source)
        dist, j = tree.query(moved, distance_upper_bound=radius)
        ok = np.isfinite(dist)
        if ok.sum() < 10:
            break
        p, q, n = moved[ok], target[j[ok]], normals[j[ok]]
        r = np.einsum("ij,ij->i", p - q, n)
        jac = _line_jacobian(p, n)
        w = 1.0 / (1.0 + (r / inlier_m) ** 2)
        h = (jac * w[:, None]).T @ jac + 1e-9 * np.eye(3)
        dx = -np.linalg.solve(h, (jac * w[:, None]).T @ r)
        step = Pose2(float(dx[0]), float(dx[1]), float(dx[2]))
        pose = step.compose(pose)  # the correction is applied in the target frame
        if abs(dx[0]) + abs(dx[1]) < 1e-5 and abs(dx[2]) < 1e-6:
            break
    return _score(source, target, tree, normals, pose, inlier_m, point_std)


def _score(source, target, tree, normals, pose, inlier_m, point_std) -> IcpMatch:
    moved = pose.transform(source)
    dist, j = tree.query(moved)
    near = dist < inlier_m
    # the target's points in the overlap: those within the source's reach (2 m of a moved point)
    back, _ = cKDTree(moved).query(target)
    overlap = back < 2.0
    fit_src = float(near.mean())
    fit_tgt = float((back[overlap] < inlier_m).mean()) if overlap.any() else 0.0
    p, n = moved[near], normals[j[near]]
    r = np.einsum("ij,ij->i", p - target[j[near]], n)
    # the Jacobian is about a correction in the target frame (left); a correction in the pose's
    # own frame (right) moves the point by the pose's adjoint: J_right = J_left Ad(pose)
    j_right = _line_jacobian(p, n) @ pose.adjoint()
    info = j_right.T @ j_right / point_std**2
    rmse = float(np.sqrt(np.mean(r**2))) if len(r) else math.inf
    return IcpMatch(pose, min(fit_src, fit_tgt), rmse, int(near.sum()), info)
