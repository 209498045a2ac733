"""SLAM from raw sensors: a pose estimator (kiss-icp scan-to-map odometry, with or without a
loop-closing pose graph, or the labelled oracle) and the log-odds occupancy grid it draws in the
start-anchored map frame.

``kiss_icp`` and ``gtsam`` are imported lazily, inside ``KissIcpOdometry`` and ``PoseGraph.optimize``.
"""

from .estimators import ESTIMATORS, make_pose_estimator
from .occupancy import OccupancyGrid
from .odometry import GroundTruthPose, KissIcpOdometry, WheelOdometryPose
from .posegraph import PoseGraphSlam

__all__ = [
    "ESTIMATORS",
    "GroundTruthPose",
    "KissIcpOdometry",
    "OccupancyGrid",
    "PoseGraphSlam",
    "WheelOdometryPose",
    "make_pose_estimator",
]
