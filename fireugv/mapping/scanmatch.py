"""Point-to-line scan-to-map odometry: each scan aligned to a local map of the latest scans.

``PointToLineOdometry`` predicts the pose with the wheel-odometry increment, aligns the scan's
densified returns to a local map (the last ``icp.window`` scans that moved the robot at least
``icp.add_dist`` / ``icp.add_yaw``, in the map frame) by point-to-line ICP (``loops.icp_2d``: each
point's distance to the local map's surface, not to its nearest point), and weighs the correction
against the wheels' prior by the match's own point-to-line information, ``(H + P^-1)^-1 H c``.

Against ``KissIcpOdometry`` (point-to-point to a voxel map) on the laps of ``benchmarks/
bench_slam.py``: a 180-degree laser drifts about a degree of heading over two laps of the 50 x 30 m
loop here and 7 degrees with kiss-icp, because point-to-point matching slides the sparse returns of
a half scan toward the map's beam pattern, and a line through the map's points does not. It costs
10-15 ms per scan in numpy and scipy against kiss-icp's 0.5 ms in C++: the estimator for logs
(``fireugv slam``) and the pose graph's front-end, not the simulator's per-step default.
"""

from __future__ import annotations

import logging
import math
from collections import deque

import numpy as np

from ..config import MappingConfig
from ..geometry import Pose2
from ..types import LidarScan, OdometryReading
from .loops import IcpTarget, icp_2d, voxel_down
from .odometry import WheelScale, densify, wheel_prior_information

log = logging.getLogger(__name__)


class PointToLineOdometry:
    """Scan-to-local-map point-to-line ICP weighed against the wheel-odometry prior.

    ``fallbacks`` counts the scans that were not registered (too few returns, or a match below
    ``icp.min_fitness``): the pose followed the wheels for them.
    """

    label = "point-to-line ICP"
    revision = 0  # past poses never change

    def __init__(self, cfg: MappingConfig):
        self.cfg = cfg
        self.reset()

    def reset(self) -> None:
        self.pose = Pose2()
        self.fallbacks = 0
        self._clouds: deque[np.ndarray] = deque(maxlen=self.cfg.icp.window)
        self._target: IcpTarget | None = None
        self._last_added: Pose2 | None = None
        self._scale = WheelScale(self.cfg)

    @property
    def wheel_scale(self) -> float:
        """Estimated true / measured wheel distance (``WheelScale``)."""
        return self._scale.value

    def update(
        self, scan: LidarScan, odom: OdometryReading, true_pose: Pose2 | None = None
    ) -> Pose2:
        """Register ``scan`` (taken with ``odom``); ``true_pose`` is ignored (never an input)."""
        c, m = self.cfg, self.cfg.icp
        k = self._scale.value
        delta = Pose2(odom.delta.x * k, odom.delta.y * k, odom.delta.yaw)
        predicted = self.pose.compose(delta)
        if int(np.isfinite(scan.ranges_m).sum()) < c.min_points:
            return self._follow_wheels(predicted, "too few returns")
        points = voxel_down(densify(scan, c.densify_step, c.densify_max_gap), m.voxel)
        if not self._clouds:
            self.pose = predicted
            self._add(points)
            return self.pose
        if self._target is None:
            self._target = IcpTarget(voxel_down(np.concatenate(self._clouds), m.voxel))
        match = icp_2d(points, self._target, predicted, iterations=m.iterations,
                       max_dist=m.max_dist, inlier_m=c.graph.inlier_m, point_std=c.point_std)  # fmt: skip
        if match.fitness < m.min_fitness or match.inliers < c.min_points:
            return self._follow_wheels(predicted, f"fitness {match.fitness:.2f}")
        correction = predicted.between(match.pose).as_array()
        info = match.information
        step = np.linalg.solve(info + wheel_prior_information(c, delta), info @ correction)
        self._scale.update(odom.delta, correction, info)
        self.pose = predicted.compose(Pose2(float(step[0]), float(step[1]), float(step[2])))
        self._add(points)
        return self.pose

    def _add(self, points: np.ndarray) -> None:
        """Put the scan into the local map if the robot moved enough since the last one there."""
        m, last = self.cfg.icp, self._last_added
        if last is not None:
            d = last.between(self.pose)
            if math.hypot(d.x, d.y) < m.add_dist and abs(d.yaw) < m.add_yaw:
                return
        self._clouds.append(self.pose.transform(points))
        self._target = None
        self._last_added = self.pose

    def _follow_wheels(self, predicted: Pose2, why: str) -> Pose2:
        log.debug("point-to-line odometry skipped a scan (%s): following wheel odometry", why)
        self.fallbacks += 1
        self.pose = predicted
        return predicted
