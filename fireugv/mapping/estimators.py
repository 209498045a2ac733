"""The pose estimators by the name ``mapping.pose`` gives them."""

from __future__ import annotations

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
