"""Pose estimators: where the robot is in the map frame, from its scans and wheel odometry.

The map frame is the robot's pose at ``reset`` (identity there), the frame the occupancy grid is
drawn in. Every estimator has one verb, ``update(scan, odom, true_pose=None) -> Pose2``, called once
per scan with the wheel-odometry reading taken at the same instant (its ``delta`` is the motion since
the previous scan), and a ``label`` that every result carries:

``KissIcpOdometry``  scan-to-map ICP (kiss-icp) on the 2D scan lifted to z = 0, weighed against the
                     wheel-odometry prior
``GroundTruthPose``  the true pose, start-anchored: the labelled oracle ablation (and the fast mode)
``WheelOdometryPose`` the integrated wheel odometry alone: the baseline kiss-icp must beat

``fireugv.mapping.posegraph.PoseGraphSlam`` adds keyframes and loop closure to ``KissIcpOdometry``;
``fireugv.mapping.estimators`` names them all for ``mapping.pose``.

This is the one module that imports ``kiss_icp``.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ..config import MappingConfig
from ..geometry import Pose2
from ..types import LidarScan, OdometryReading

log = logging.getLogger(__name__)


def pose_to_se3(pose: Pose2) -> np.ndarray:
    """(4, 4) homogeneous transform of a planar pose (z = 0, rotation about z)."""
    t = np.eye(4)
    t[:3, :3] = [
        [math.cos(pose.yaw), -math.sin(pose.yaw), 0.0],
        [math.sin(pose.yaw), math.cos(pose.yaw), 0.0],
        [0.0, 0.0, 1.0],
    ]
    t[:2, 3] = (pose.x, pose.y)
    return t


def se3_to_pose(t: np.ndarray) -> Pose2:
    """The planar part of a (4, 4) transform: x, y and the heading of its x axis."""
    return Pose2(float(t[0, 3]), float(t[1, 3]), math.atan2(t[1, 0], t[0, 0]))


def _full_circle(angles_rad: np.ndarray) -> bool:
    """Whether the beams go all the way round (the last one's neighbour is the first)."""
    if len(angles_rad) < 2:
        return False
    spacing = (angles_rad[-1] - angles_rad[0]) / (len(angles_rad) - 1)
    return bool(abs(spacing * len(angles_rad) - 2 * math.pi) < 0.5 * abs(spacing))


def densify(scan: LidarScan, step: float, max_gap: float) -> np.ndarray:
    """(k, 2) [m] robot-frame points: the finite returns, and between each pair of neighbouring returns
    closer than ``max_gap`` the points of the segment joining them every ``step`` (none if 0).

    A 180-beam scan is sparse (2 degrees: 10 cm apart at 3 m); joining the returns along the surface
    gives point-to-point ICP a map dense enough that its nearest neighbours approach the surface's
    line, instead of pulling each scan along walls towards the previous scan's beam pattern.
    """
    a = scan.angles_rad.astype(np.float64)
    p = scan.points()
    if step <= 0 or len(p) < 2:
        return p
    d = np.concatenate([p[1:], p[:1]]) - p  # to the next finite return counter-clockwise
    gap = np.hypot(d[:, 0], d[:, 1])
    joined = gap < max_gap
    joined[-1] &= _full_circle(a)  # the last return joins the first only on a 360-degree scanner
    n = np.where(joined, np.ceil(gap / step).astype(np.int64), 1)
    i = np.repeat(np.arange(len(p)), n)
    f = (np.arange(len(i)) - (np.cumsum(n) - n)[i]) / n[i]
    return p[i] + f[:, None] * d[i]


def point_to_line_information(scan: LidarScan, max_gap: float, point_std: float) -> np.ndarray:
    """(3, 3) information of a scan's returns about a small robot-frame correction ``(dx, dy, dyaw)``.

    Each return with both neighbours within ``max_gap`` constrains the correction along its surface
    normal ``n`` with std ``point_std``: ``H = sum J^T J / point_std^2``, ``J = [n_x, n_y, p x n]``
    (the point-to-line Hessian, Censi, "An accurate closed-form estimate of ICP's covariance", ICRA
    2007). A corridor gives almost none along its axis: that is where ICP must not be trusted.
    """
    r = np.where(np.isfinite(scan.ranges_m), scan.ranges_m, np.nan).astype(np.float64)
    a = scan.angles_rad.astype(np.float64)
    p = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)  # NaN rows: no return
    nxt, prv = np.concatenate([p[1:], p[:1]]), np.concatenate([p[-1:], p[:-1]])
    d = nxt - p
    with np.errstate(invalid="ignore"):
        gap = np.hypot(d[:, 0], d[:, 1]) < max_gap  # to the next return; the previous one's below
    good = gap & np.concatenate([gap[-1:], gap[:-1]])
    if not _full_circle(a):
        good[[0, -1]] = False
    t = nxt[good] - prv[good]
    t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
    q = p[good]
    jac = np.stack([-t[:, 1], t[:, 0], q[:, 0] * t[:, 0] + q[:, 1] * t[:, 1]], axis=1)
    return jac.T @ jac / point_std**2


def wheel_prior_information(cfg: MappingConfig, delta: Pose2) -> np.ndarray:
    """(3, 3) inverse covariance of the wheel-odometry prediction over the step ``delta`` (the
    ``prior_*`` fields): an ICP correction ``c`` of information ``H`` is weighed against it,
    ``(H + P^-1)^-1 H c``."""
    dist = math.hypot(delta.x, delta.y)
    std_t = cfg.prior_min_trans + cfg.prior_trans_std * dist
    std_r = cfg.prior_min_rot + cfg.prior_rot_std * abs(delta.yaw) + cfg.prior_rot_per_m * dist
    return np.diag([std_t**-2, std_t**-2, std_r**-2])


class WheelScale:
    """The wheels' distance scale (true / measured), the weighted least-squares ratio of the
    along-track distance ICP finds to the distance the wheels measured: a wheel-radius error is the
    wheels' one systematic drift, and along a corridor nothing else corrects it. A step counts by
    how well the scan fixes its along-track position; the prior (1) weighs ``scale_prior_steps``
    steps."""

    def __init__(self, cfg: MappingConfig):
        self.cfg = cfg
        self.value = 1.0
        self._weight = cfg.scale_prior_steps / cfg.prior_trans_std**2
        self._sum = self._weight * self.value

    def update(self, measured: Pose2, correction: np.ndarray, info: np.ndarray) -> None:
        """Fold in one step: the wheels' ``measured`` increment, the robot-frame ``correction``
        ICP made to the scaled prediction, and the ICP's (3, 3) ``info``."""
        dist = math.hypot(measured.x, measured.y)
        if dist < 1e-3:
            return
        u = np.array([measured.x, measured.y]) / dist
        try:
            var = float(u @ np.linalg.inv(info)[:2, :2] @ u)  # [m^2] ICP's along-track variance
        except np.linalg.LinAlgError:
            return
        along = self.value * dist + float(u @ correction[:2])
        weight = dist**2 / (var + (self.cfg.prior_trans_std * dist) ** 2)
        if not (math.isfinite(weight) and weight > 0):
            return
        self._weight += weight
        self._sum += weight * along / dist
        self.value = self._sum / self._weight


class KissIcpOdometry:
    """Scan-to-map LiDAR odometry with kiss-icp (Vizzo et al., "KISS-ICP: In Defense of Point-to-Point
    ICP", RA-L 2023) on planar scans lifted to z = 0, with wheel odometry as the motion prior.

    Per scan: predict the pose with the wheel-odometry increment (not kiss-icp's constant-velocity
    model, which locks onto wrong alignments during abrupt in-place turns: each miss a permanent
    heading error), scaled by the running wheel-scale estimate; densify the returns along surfaces
    (``densify``); align them to kiss-icp's voxel map from the prediction; combine the ICP
    correction with the prediction by their information (``point_to_line_information`` against the
    prior's per-step covariance), so that along a corridor's axis, where the walls say nothing, the
    wheels are followed rather than ICP's slide; refine the wheel scale from the steps the scan
    does fix; add the scan to the local map at that pose. kiss-icp's own parts run one by one (its
    ``register_frame`` would add the scan at the unweighed pose). Deskewing is off (the simulated
    scan is instantaneous). Each step was measured in ``benchmarks/bench_slam.py`` on the train and
    val maps: the constant-velocity prediction drifts metres; densifying cut the ATE by a third,
    weighing by half again, the wheel scale took the worst corridor drive from 0.22 to 0.09 m.

    A scan with fewer than ``cfg.min_points`` returns, or one kiss-icp fails on, is not registered:
    the pose follows the wheel-odometry increment for that step (``fallbacks`` counts them).
    """

    label = "kiss-icp"
    revision = 0  # past poses never change (``PoseGraphSlam`` counts its corrections)

    def __init__(self, cfg: MappingConfig):
        self.cfg = cfg
        self.reset()

    def _kiss_config(self):
        from kiss_icp.config import KISSConfig
        from kiss_icp.config.config import (
            AdaptiveThresholdConfig,
            DataConfig,
            RegistrationConfig,
        )
        from kiss_icp.config.config import MappingConfig as KissMappingConfig

        c = self.cfg
        return KISSConfig(
            data=DataConfig(max_range=c.max_range, min_range=c.min_range, deskew=False),
            mapping=KissMappingConfig(
                voxel_size=c.voxel_size, max_points_per_voxel=c.max_points_per_voxel
            ),
            registration=RegistrationConfig(max_num_threads=c.icp_threads),
            adaptive_threshold=AdaptiveThresholdConfig(
                initial_threshold=c.initial_threshold, min_motion_th=c.min_motion_th
            ),
        )

    def reset(self) -> None:
        """Forget the local map: the next scan defines the map frame's origin."""
        from kiss_icp.kiss_icp import KissICP

        c = self.cfg
        self._icp = KissICP(self._kiss_config())
        self.pose = Pose2()
        self.fallbacks = 0
        self._scale = WheelScale(c)

    def update(
        self, scan: LidarScan, odom: OdometryReading, true_pose: Pose2 | None = None
    ) -> Pose2:
        """Register ``scan`` (taken with ``odom``); ``true_pose`` is ignored (never an input).

        Returns the robot's pose in the map frame.
        """
        c = self.cfg
        k = self.wheel_scale
        delta = Pose2(odom.delta.x * k, odom.delta.y * k, odom.delta.yaw)
        predicted = self.pose.compose(delta)
        if int(np.isfinite(scan.ranges_m).sum()) < c.min_points:
            return self._follow_wheels(predicted, "too few returns")
        xy = densify(scan, c.densify_step, c.densify_max_gap)
        frame = np.zeros((len(xy), 3))  # lifted to z = 0
        frame[:, :2] = xy
        icp = self._icp
        try:
            source, keep = icp.voxelize(icp.preprocessor.preprocess(frame, np.zeros(0), np.eye(4)))
            sigma = icp.adaptive_threshold.get_threshold()
            guess = pose_to_se3(predicted)
            aligned = icp.registration.align_points_to_map(
                points=source, voxel_map=icp.local_map, initial_guess=guess,
                max_correspondance_distance=3 * sigma, kernel=sigma,
            )  # fmt: skip
        except (RuntimeError, ValueError) as e:
            return self._follow_wheels(predicted, str(e))
        if not np.isfinite(aligned).all():
            return self._follow_wheels(predicted, "non-finite alignment")
        icp.adaptive_threshold.update_model_deviation(np.linalg.inv(guess) @ aligned)
        correction = predicted.between(se3_to_pose(aligned)).as_array()
        info = point_to_line_information(scan, c.densify_max_gap, c.point_std)
        step = np.linalg.solve(info + self._prior_information(delta), info @ correction)
        self._scale.update(odom.delta, correction, info)
        self.pose = predicted.compose(Pose2(float(step[0]), float(step[1]), float(step[2])))
        icp.local_map.update(keep, pose_to_se3(self.pose))
        return self.pose

    @property
    def wheel_scale(self) -> float:
        """Estimated true / measured wheel distance (``WheelScale``)."""
        return self._scale.value

    def _prior_information(self, delta: Pose2) -> np.ndarray:
        return wheel_prior_information(self.cfg, delta)

    def _follow_wheels(self, predicted: Pose2, why: str) -> Pose2:
        log.debug("kiss-icp skipped a scan (%s): following wheel odometry", why)
        self.fallbacks += 1
        self.pose = predicted
        return predicted


class GroundTruthPose:
    """The oracle: the true pose seen from the true start pose (the same start-anchored map frame).

    For the ablation that takes SLAM error out, and for speed; every output says so by ``label``.
    """

    label = "ground-truth pose (oracle)"
    revision = 0  # past poses never change (``PoseGraphSlam`` counts its corrections)

    def __init__(self, cfg: MappingConfig | None = None):
        self.cfg = cfg
        self.reset()

    def reset(self) -> None:
        self.start: Pose2 | None = None

    def update(
        self, scan: LidarScan, odom: OdometryReading, true_pose: Pose2 | None = None
    ) -> Pose2:
        if true_pose is None:
            raise ValueError(
                f"{type(self).__name__}.update: true_pose is required (the oracle mode)"
            )
        if self.start is None:
            self.start = true_pose
        return self.start.between(true_pose)


class WheelOdometryPose:
    """Wheel odometry alone (its integrated ``pose``: identity at reset, drifting)."""

    label = "wheel odometry"
    revision = 0  # past poses never change (``PoseGraphSlam`` counts its corrections)

    def __init__(self, cfg: MappingConfig | None = None):
        self.cfg = cfg

    def reset(self) -> None:
        pass

    def update(
        self, scan: LidarScan, odom: OdometryReading, true_pose: Pose2 | None = None
    ) -> Pose2:
        return odom.pose

