"""A pose-graph back-end behind the estimators' one verb, ``update(scan, odom) -> Pose2``.

``PoseGraphSlam`` keeps a scan-to-map odometry as its front-end (``graph.front_end``:
``KissIcpOdometry`` or ``PointToLineOdometry``) and adds what it cannot do alone: undo its drift
when the robot comes back to a place it has mapped.

- **Keyframes** every ``graph.keyframe_dist`` metres or ``graph.keyframe_yaw`` radians of the
  front-end's motion; each holds the densified returns of the scans since the previous one, in
  its own frame, and a Scan Context descriptor of them (``fireugv.mapping.loops``).
- **Odometry edges** join consecutive keyframes with the front-end's relative motion, its noise
  growing with the distance and the angle (``graph.odom_*``: the front-end's drift rates).
- **Loop candidates** for each new keyframe: keyframes at least ``graph.min_travel`` metres back
  along the path that lie within a radius of the current estimate that grows with the travel
  since them, and the best Scan Context matches anywhere on the path (for when the drift is
  larger than any radius).
- **Verification**: point-to-line ICP of the keyframe's cloud (and its predecessors') onto the
  candidate's (and its neighbours'), accepted when both clouds' inlier shares reach
  ``graph.min_fitness`` with a small RMS error; then the graph is optimised with the new edge, and
  an edge that the optimum still cannot fit (its Mahalanobis residual beyond the 99.9 % chi-square
  bound of 3 degrees of freedom) is dropped again as inconsistent with the rest of the map.
- **Optimisation**: GTSAM (Dellaert et al.) ``BetweenFactorPose2`` factors, a Cauchy kernel on
  the loop edges, Levenberg-Marquardt over the whole graph after each accepted loop.

The estimate returned for each scan is its keyframe's optimised pose composed with the front-end's
motion since that keyframe, so it jumps when a loop closes. ``revision`` counts the corrections:
a consumer re-renders its occupancy grid from ``scan_poses()`` when it changes.

This is the one module that imports ``gtsam``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..config import MappingConfig
from ..errors import ConfigError
from ..geometry import Pose2
from ..types import LidarScan, OdometryReading
from .loops import IcpMatch, ScanContext, icp_2d, voxel_down
from .odometry import KissIcpOdometry, densify
from .scanmatch import PointToLineOdometry

FRONT_ENDS = {"kiss_icp": KissIcpOdometry, "point_to_line": PointToLineOdometry}

CHI2_3DOF_999 = 16.27  # 99.9 % quantile of the chi-square distribution with 3 degrees of freedom


@dataclass
class Edge:
    """A relative-pose constraint: node ``j`` seen from node ``i`` is ``z``, with ``information``."""

    i: int
    j: int
    z: Pose2
    information: np.ndarray
    robust: bool = False


@dataclass
class PoseGraph:
    """Planar poses and the relative-pose edges between them, optimised with GTSAM.

    Node 0 is held where it is (the map frame is the first keyframe's). ``robust_kernel`` [sigmas]
    is the Cauchy kernel's scale on edges added with ``robust=True``.
    """

    robust_kernel: float = 1.0
    poses: list[Pose2] = field(default_factory=list)
    edges: list[Edge] = field(default_factory=list)
    odometry: list[Edge] = field(default_factory=list)
    """the odometry edges, the one into node ``i + 1`` at index ``i``"""
    chain: list[Pose2] = field(default_factory=list)
    """each node's pose composed along the odometry edges alone (never optimised)"""
    spread: list[np.ndarray] = field(default_factory=list)
    """per node ``n``: sum over the odometry edges ``e < n`` of ``Ad(chain[e + 1]) Q_e Ad(...)^T``,
    ``Q_e`` the edge's covariance: the running sum ``chain_covariance`` reads"""

    def add_node(self, pose: Pose2) -> int:
        self.poses.append(pose)
        self.chain.append(pose)
        self.spread.append(self.spread[-1].copy() if self.spread else np.zeros((3, 3)))
        return len(self.poses) - 1

    def add_edge(self, i: int, j: int, z: Pose2, information: np.ndarray, robust=False) -> Edge:
        edge = Edge(i, j, z, np.asarray(information, dtype=np.float64), robust)
        self.edges.append(edge)
        return edge

    def add_odometry(self, z: Pose2, information: np.ndarray) -> int:
        """A new node at the last one composed with ``z``, joined to it by an odometry edge."""
        k = self.add_node(self.poses[-1].compose(z))
        edge = self.add_edge(k - 1, k, z, information)
        self.odometry.append(edge)
        self.chain[k] = self.chain[k - 1].compose(z)
        adj = self.chain[k].adjoint()
        self.spread[k] = self.spread[k - 1] + adj @ np.linalg.inv(edge.information) @ adj.T
        return k

    def chain_covariance(self, j: int, k: int) -> np.ndarray:
        """(3, 3) covariance of keyframe ``k``'s pose in ``j``'s frame along the odometry edges
        between them (first order, in ``k``'s tangent space): a bound on what the graph knows of
        their relative pose (loops closed in between only make it smaller).

        Each edge's covariance reaches ``k`` through ``Ad((chain[e + 1]^-1 chain[k])^-1) =
        Ad(chain[k])^-1 Ad(chain[e + 1])``, so the sum over the edges is a difference of the
        running sums ``spread``: constant time however long the chain."""
        back = np.linalg.inv(self.chain[k].adjoint())
        return back @ (self.spread[k] - self.spread[j]) @ back.T

    def mahalanobis(self, j: int, k: int, z: Pose2, cov_z: np.ndarray) -> float:
        """Squared Mahalanobis distance of a measured pose ``z`` of ``k`` in ``j``'s frame (its
        covariance ``cov_z``) from what the graph predicts now."""
        pred = self.poses[j].between(self.poses[k])
        e = pred.between(z).as_array()
        return float(e @ np.linalg.solve(self.chain_covariance(j, k) + cov_z, e))

    def residual(self, edge: Edge) -> float:
        """Squared Mahalanobis norm of ``edge``'s error at the current poses."""
        pred = self.poses[edge.i].between(self.poses[edge.j])
        e = edge.z.between(pred).as_array()
        return float(e @ edge.information @ e)

    def optimize(self, iterations: int = 50) -> None:
        """Levenberg-Marquardt over every node, twice: every edge Gaussian first, then from that
        solution with the Cauchy kernel on the robust edges. Updates ``poses``.

        A kernel is only as good as its starting point: before the first loop closes the drift
        can put a true loop edge many sigmas from the estimate, where a Cauchy kernel gives it
        almost no weight and the loop stays open. The Gaussian pass closes it (every loop edge has
        passed verification and the graph's chi-square gate); the robust pass then weakens an
        edge that the other loops disagree with.
        """
        import gtsam

        values = gtsam.Values()
        for k, p in enumerate(self.poses):
            values.insert(k, gtsam.Pose2(p.x, p.y, p.yaw))
        params = gtsam.LevenbergMarquardtParams()
        params.setMaxIterations(iterations)
        for robust in (False, True):
            graph = self._factors(gtsam, values, robust)
            values = gtsam.LevenbergMarquardtOptimizer(graph, values, params).optimize()
        self.poses = [
            Pose2(float(q.x()), float(q.y()), float(q.theta()))
            for q in (values.atPose2(k) for k in range(len(self.poses)))
        ]

    def _factors(self, gtsam, values, robust: bool):
        graph = gtsam.NonlinearFactorGraph()
        anchor = gtsam.noiseModel.Isotropic.Sigma(3, 1e-6)
        graph.add(gtsam.PriorFactorPose2(0, gtsam.Pose2(*self.poses[0].as_array()), anchor))
        for e in self.edges:
            noise = gtsam.noiseModel.Gaussian.Information(e.information)
            if robust and e.robust:
                kernel = gtsam.noiseModel.mEstimator.Cauchy(self.robust_kernel)
                noise = gtsam.noiseModel.Robust.Create(kernel, noise)
            z = gtsam.Pose2(e.z.x, e.z.y, e.z.yaw)
            graph.add(gtsam.BetweenFactorPose2(e.i, e.j, z, noise))
        return graph


class Rows:
    """Rows appended one at a time to arrays that double their capacity: any prefix is a view,
    so a search over every keyframe so far costs no copy of them."""

    def __init__(self):
        self.arrays: list[np.ndarray] = []
        self.n = 0

    def append(self, *row) -> None:
        row = [np.asarray(v) for v in row]
        if not self.arrays:
            self.arrays = [np.empty((16, *v.shape), v.dtype) for v in row]
        if self.n == len(self.arrays[0]):
            self.arrays = [np.concatenate([a, np.empty_like(a)]) for a in self.arrays]
        for a, v in zip(self.arrays, row):
            a[self.n] = v
        self.n += 1

    def head(self, m: int) -> list[np.ndarray]:
        """The first ``m`` rows of each array."""
        return [a[:m] for a in self.arrays]


@dataclass
class Keyframe:
    """One node's own data: where the front-end put it, its cloud and its place descriptor."""

    front: Pose2
    """the front-end's pose of the keyframe (its own, drifting, frame)"""
    travel: float
    """[m] path length driven up to the keyframe"""
    cloud: np.ndarray
    """(k, 2) densified returns of the scans since the previous keyframe, in this keyframe's frame"""
    descriptor: np.ndarray
    scan: int
    """the index of the scan that made the keyframe (0 = the first scan since reset)"""


class PoseGraphSlam:
    """A scan-to-map odometry (``graph.front_end``) with keyframes, verified loop closures and a
    GTSAM pose graph.

    Attributes besides the estimator's ``pose``: ``revision`` (accepted loop closures so far: the
    poses of past scans changed when it grows), ``loops_found`` (candidates verified by ICP),
    ``loops_accepted``, ``loops_rejected`` (passed ICP, then inconsistent with the graph),
    ``loops_gated`` (Scan Context look-alikes the graph's uncertainty rules out before ICP) and
    ``optimize_ms`` (time spent in the optimiser).
    """

    STATS = ("loops_found", "loops_accepted", "loops_rejected", "loops_gated", "optimize_ms")
    """the counters a run reports (``estimators.loop_stats``)"""

    def __init__(self, cfg: MappingConfig):
        self.cfg = cfg
        if cfg.graph.front_end not in FRONT_ENDS:
            raise ConfigError(f"mapping.graph.front_end: expected one of {', '.join(FRONT_ENDS)}, "
                              f"got {cfg.graph.front_end!r}")  # fmt: skip
        self.front = FRONT_ENDS[cfg.graph.front_end](cfg)
        self.context = ScanContext(max_range=cfg.graph.context_range)
        self.reset()

    def reset(self) -> None:
        self.front.reset()
        g = self.cfg.graph
        self.graph = PoseGraph(g.robust_kernel)
        self.keyframes: list[Keyframe] = []
        self._places = Rows()  # per keyframe: travel, descriptor spectrum, ring norms
        self._scans: list[tuple[LidarScan, int, Pose2]] = []  # scan, keyframe, pose from it
        self._pending: list[np.ndarray] = []  # front-frame points since the last keyframe
        self._last_front: Pose2 | None = None
        self._travel = 0.0
        self._cooldown = 0
        self.pose = Pose2()
        self.revision = 0
        self.loops_found = self.loops_accepted = self.loops_rejected = self.loops_gated = 0
        self.optimize_ms = 0.0

    @property
    def label(self) -> str:
        return f"{self.front.label} + pose graph"

    @property
    def fallbacks(self) -> int:
        return self.front.fallbacks

    def update(
        self, scan: LidarScan, odom: OdometryReading, true_pose: Pose2 | None = None
    ) -> Pose2:
        """Register ``scan`` (taken with ``odom``); ``true_pose`` is ignored (never an input)."""
        c = self.cfg
        p = self.front.update(scan, odom)
        if self._last_front is not None:
            self._travel += math.hypot(p.x - self._last_front.x, p.y - self._last_front.y)
        self._last_front = p
        self._pending.append(p.transform(densify(scan, c.densify_step, c.densify_max_gap)))
        if not self.keyframes or self._moved_enough(self.keyframes[-1].front, p):
            self._add_keyframe(p)
        k = len(self.keyframes) - 1
        rel = self.keyframes[k].front.between(p)
        self._scans.append((scan, k, rel))
        self.pose = self.graph.poses[k].compose(rel)
        return self.pose

    def finish(self) -> None:
        """Optimise the graph once more with every edge so far (at the end of a log)."""
        if len(self.graph.poses) > 1 and len(self.graph.edges) > len(self.graph.odometry):
            self.graph.optimize()
            self.revision += 1

    # ------------------------------------------------------------------ reading the result
    def scan_poses(self):
        """Every scan so far with its current (corrected) pose: ``(scan, Pose2)`` pairs, in order."""
        poses = self.graph.poses
        return [(scan, poses[k].compose(rel)) for scan, k, rel in self._scans]

    def trajectory(self) -> np.ndarray:
        """(N, 3) corrected ``x, y, yaw`` of every scan so far."""
        poses = self.graph.poses
        return np.array([poses[k].compose(rel).as_array() for _, k, rel in self._scans])

    # ------------------------------------------------------------------ keyframes and edges
    def _moved_enough(self, a: Pose2, b: Pose2) -> bool:
        g = self.cfg.graph
        d = a.between(b)
        return math.hypot(d.x, d.y) >= g.keyframe_dist or abs(d.yaw) >= g.keyframe_yaw

    def _add_keyframe(self, p: Pose2) -> None:
        g = self.cfg.graph
        cloud = voxel_down(p.inverse().transform(np.concatenate(self._pending)), g.cloud_voxel)
        self._pending = []
        kf = Keyframe(p, self._travel, cloud, self.context.describe(cloud), len(self._scans))
        self._places.append(kf.travel, *self.context.spectra(kf.descriptor))
        if not self.keyframes:
            self.graph.add_node(p)
        else:
            z = self.keyframes[-1].front.between(p)
            self.graph.add_odometry(z, self._odometry_information(z))
        self.keyframes.append(kf)
        if self._cooldown > 0:
            self._cooldown -= 1
        else:
            self._close_loop(len(self.keyframes) - 1)

    def _odometry_information(self, z: Pose2) -> np.ndarray:
        g = self.cfg.graph
        dist = math.hypot(z.x, z.y)
        std_t = g.odom_min_std + g.odom_trans_std * dist
        std_r = g.odom_min_std + g.odom_rot_std * abs(z.yaw) + g.odom_rot_per_m * dist
        return np.diag([std_t**-2, std_t**-2, std_r**-2])

    # ------------------------------------------------------------------ loop closure
    def _submap(self, k: int, before: int, after: int) -> np.ndarray:
        """Clouds of keyframes ``k - before .. k + after`` in keyframe ``k``'s frame (current poses)."""
        poses = self.graph.poses
        lo, hi = max(0, k - before), min(len(self.keyframes) - 1, k + after)
        parts = [
            poses[k].between(poses[i]).transform(self.keyframes[i].cloud) for i in range(lo, hi + 1)
        ]
        return voxel_down(np.concatenate(parts), self.cfg.graph.cloud_voxel)

    def candidates(self, k: int) -> list[tuple[int, Pose2]]:
        """Loop candidates of keyframe ``k``: ``(j, guess)`` with ``guess`` the pose of ``k`` in
        ``j``'s frame to start ICP from."""
        g = self.cfg.graph
        kf, poses = self.keyframes[k], self.graph.poses
        travel, spectra, norms = self._places.head(k)
        # travel only grows: the keyframes far enough back along the path are a prefix
        old = np.arange(int(np.searchsorted(travel, kf.travel - g.min_travel, side="right")))
        if len(old) == 0:
            return []
        out: dict[int, Pose2] = {}
        xy = np.array([[poses[j].x, poses[j].y] for j in old])
        dist = np.hypot(xy[:, 0] - poses[k].x, xy[:, 1] - poses[k].y)
        radius = g.search_radius + g.search_per_m * (kf.travel - travel[old])
        near = old[dist <= radius]
        for j in near[np.argsort(dist[dist <= radius])][:3]:
            out[int(j)] = poses[int(j)].between(poses[k])
        sim, yaw = self.context.match_spectra(kf.descriptor, spectra[: len(old)], norms[: len(old)])
        # a place that looks the same is a candidate only if the graph's own uncertainty allows
        # the robot to be there (a descriptor's centre is good to a metre, its heading to a sector)
        slack = np.diag([1.0, 1.0, (2 * math.pi / self.context.sectors) ** 2])
        for i in np.argsort(-sim)[: g.context_candidates]:
            j = int(old[i])
            guess = Pose2(0.0, 0.0, float(yaw[i]))
            if sim[i] < g.min_similarity or j in out:
                continue
            if self.graph.mahalanobis(j, k, guess, slack) <= CHI2_3DOF_999:
                out[j] = guess
            else:
                self.loops_gated += 1
        return list(out.items())

    def verify(self, k: int, j: int, guess: Pose2) -> IcpMatch | None:
        """ICP of keyframe ``k``'s recent submap onto ``j``'s; the match if it passes."""
        g = self.cfg.graph
        s = g.submap_keyframes
        match = icp_2d(self._submap(k, s, 0), self._submap(j, s, s), guess,
                       inlier_m=g.inlier_m, point_std=self.cfg.point_std)  # fmt: skip
        if match.fitness >= g.min_fitness and match.rmse <= g.max_rmse:
            return match
        return None

    def _close_loop(self, k: int) -> None:
        g = self.cfg.graph
        passed = []  # (mahalanobis distance from the graph's prediction, j, match, covariance)
        for j, guess in self.candidates(k):
            self.loops_found += 1
            match = self.verify(k, j, guess)
            if match is None:
                continue
            cov = np.linalg.inv(match.information + 1e-9 * np.eye(3)) + np.diag(
                np.square(g.loop_min_std)
            )
            d2 = self.graph.mahalanobis(j, k, match.pose, cov)
            if d2 <= CHI2_3DOF_999:
                passed.append((d2, j, match, cov))
            else:
                self.loops_rejected += 1
        if not passed:
            return
        _, j, match, cov = min(passed, key=lambda p: p[0])
        saved = list(self.graph.poses)
        edge = self.graph.add_edge(j, k, match.pose, np.linalg.inv(cov), robust=True)
        t0 = time.perf_counter()
        self.graph.optimize()
        self.optimize_ms += 1e3 * (time.perf_counter() - t0)
        if self.graph.residual(edge) > CHI2_3DOF_999:  # the rest of the map disagrees
            self.graph.edges.pop()
            self.graph.poses = saved
            self.loops_rejected += 1
            return
        self.loops_accepted += 1
        self.revision += 1
        self._cooldown = g.cooldown
