"""SLAM from raw sensors: a pose estimator (kiss-icp scan-to-map odometry, or the labelled oracle)
and the log-odds occupancy grid it draws in the start-anchored map frame.

``kiss_icp`` is imported lazily, inside ``KissIcpOdometry`` only.
"""

from .occupancy import OccupancyGrid
from .odometry import (
    ESTIMATORS,
    GroundTruthPose,
    KissIcpOdometry,
    WheelOdometryPose,
    make_pose_estimator,
)

__all__ = [
    "ESTIMATORS",
    "GroundTruthPose",
    "KissIcpOdometry",
    "OccupancyGrid",
    "WheelOdometryPose",
    "make_pose_estimator",
]
