"""The pose estimators by the name ``mapping.pose`` gives them."""

from __future__ import annotations

import numpy as np

from ..config import MappingConfig
from ..errors import ConfigError
from .odometry import GroundTruthPose, KissIcpOdometry, WheelOdometryPose
from .posegraph import PoseGraphSlam
from .scanmatch import PointToLineOdometry

ESTIMATORS = {
    "kiss_icp": KissIcpOdometry,
    "point_to_line": PointToLineOdometry,
    "pose_graph": PoseGraphSlam,
    "ground_truth": GroundTruthPose,
    "wheel_odometry": WheelOdometryPose,
}


def make_pose_estimator(cfg: MappingConfig):
    """The estimator ``cfg.pose`` names (one of ``ESTIMATORS``)."""
    if cfg.pose not in ESTIMATORS:
        raise ConfigError(
            f"mapping.pose: expected one of {', '.join(ESTIMATORS)}, got {cfg.pose!r}"
        )
    return ESTIMATORS[cfg.pose](cfg)


def draw_scan(grid, estimator, scan, pose, revision: int) -> None:
    """Fold ``scan`` at ``pose`` (the estimate just returned) into the occupancy ``grid``; when the
    estimator's ``revision`` has moved past ``revision`` (its value before ``update``: a loop
    closed and past poses moved), draw the grid afresh from every scan's corrected pose."""
    if estimator.revision != revision:
        grid.rebuild(estimator.scan_poses())
    else:
        grid.update(scan, pose)


def final_trajectory(estimator, online: np.ndarray) -> np.ndarray:
    """(N, 3) the trajectory after the last scan: the pose graph's, optimised once more
    (``finish``), or ``online``, the poses as given, for an estimator that never revises them."""
    if not hasattr(estimator, "trajectory"):
        return online
    estimator.finish()
    return estimator.trajectory()


def loop_stats(estimator) -> dict:
    """The loop-closure counters, optimiser time and keyframe count of a ``PoseGraphSlam``, or {}
    for the others."""
    if not isinstance(estimator, PoseGraphSlam):
        return {}
    return {**{k: getattr(estimator, k) for k in PoseGraphSlam.STATS},
            "keyframes": len(estimator.keyframes)}  # fmt: skip
