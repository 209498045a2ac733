"""Point-to-line scan-to-map odometry on synthetic scans of a known room."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fireugv.config import MappingConfig
from fireugv.errors import ConfigError
from fireugv.geometry import Pose2
from fireugv.mapping import make_pose_estimator
from fireugv.mapping.posegraph import PoseGraphSlam
from fireugv.mapping.scanmatch import PointToLineOdometry
from fireugv.types import LidarScan, OdometryReading

# an L-shaped room with a pillar: every direction is fixed by some wall
WALLS = np.array([[-4, -3, 6, -3], [6, -3, 6, 1], [6, 1, 2, 1], [2, 1, 2, 4], [2, 4, -4, 4],
                  [-4, 4, -4, -3], [0, 0, 0.5, 0], [0.5, 0, 0.5, 0.5], [0.5, 0.5, 0, 0.5],
                  [0, 0.5, 0, 0]], dtype=float)  # fmt: skip
ANGLES = np.linspace(-math.pi / 2, math.pi / 2, 181).astype(np.float32)  # a 180-degree laser


def scan_at(pose: Pose2, rng) -> LidarScan:
    """Ray-cast ``WALLS`` from ``pose``: 181 beams over 180 degrees to 8 m, 1 cm noise."""
    a = pose.yaw + ANGLES.astype(np.float64)
    d = np.stack([np.cos(a), np.sin(a)], axis=1)  # (n, 2)
    p, q = WALLS[:, :2], WALLS[:, 2:]
    e = q - p  # (m, 2)
    o = p - [pose.x, pose.y]
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (o[None, :, 0] * e[None, :, 1] - o[None, :, 1] * e[None, :, 0]) / den
        u = (o[None, :, 0] * d[:, None, 1] - o[None, :, 1] * d[:, None, 0]) / den
    t = np.where((t > 0) & (u >= 0) & (u <= 1), t, np.inf).min(axis=1)
    r = np.where(t < 8.0, t + rng.normal(0, 0.01, len(t)), np.inf).astype(np.float32)
    return LidarScan(ANGLES, r, 8.0)


def drive(est, steps, scale=1.0, yaw_bias=0.0, seed=0):
    """A loop round the room; the wheels report ``scale`` x the distance and ``yaw_bias`` per
    step extra. Returns (true poses, estimated poses, wheel poses)."""
    rng = np.random.default_rng(seed)
    truth, wheels = Pose2(-2.0, -1.5, 0.0), Pose2(-2.0, -1.5, 0.0)
    start = truth
    out_t, out_e, out_w = [], [], []
    est.update(scan_at(truth, rng), OdometryReading(Pose2(), Pose2(), 0.0, 0.0))
    for k in range(steps):
        z = Pose2(0.15, 0.0, 0.0) if (k // 12) % 2 == 0 else Pose2(0.0, 0.0, math.pi / 12)
        truth = truth.compose(z)
        measured = Pose2(z.x * scale, z.y * scale, z.yaw + yaw_bias)
        wheels = wheels.compose(measured)
        pose = est.update(scan_at(truth, rng), OdometryReading(measured, start.between(wheels), 0, 0))
        out_t.append(start.between(truth))
        out_e.append(pose)
        out_w.append(start.between(wheels))
    return out_t, out_e, out_w


def err(a: Pose2, b: Pose2) -> float:
    return math.hypot(a.x - b.x, a.y - b.y)


def test_point_to_line_odometry_tracks_the_truth_where_the_wheels_drift():
    est = PointToLineOdometry(MappingConfig(size=20.0))
    truth, estimate, wheels = drive(est, 48, scale=1.08, yaw_bias=math.radians(0.8))
    assert err(wheels[-1], truth[-1]) > 0.3
    assert err(estimate[-1], truth[-1]) < 0.05
    assert abs(math.remainder(estimate[-1].yaw - truth[-1].yaw, 2 * math.pi)) < math.radians(0.5)
    assert est.fallbacks == 0
    assert 1 / 1.08 - 0.01 < est.wheel_scale < 0.97  # on its way from 1 to the true 1 / 1.08


def test_a_scan_with_too_few_returns_follows_the_wheels():
    est = PointToLineOdometry(MappingConfig(size=20.0))
    empty = LidarScan(ANGLES, np.full(len(ANGLES), np.inf, np.float32), 8.0)
    pose = est.update(empty, OdometryReading(Pose2(0.2, 0.0, 0.1), Pose2(0.2, 0.0, 0.1), 0, 0))
    np.testing.assert_allclose(pose.as_array(), [0.2, 0.0, 0.1], atol=1e-12)
    assert est.fallbacks == 1


def test_point_to_line_is_a_mapping_pose_and_a_pose_graph_front_end():
    cfg = MappingConfig(size=20.0, pose="point_to_line")
    assert isinstance(make_pose_estimator(cfg), PointToLineOdometry)
    from fireugv.config import override

    graph = PoseGraphSlam(override(cfg, {"graph": {"front_end": "point_to_line"}}))
    assert isinstance(graph.front, PointToLineOdometry)
    assert graph.label == "point-to-line ICP + pose graph"
    with pytest.raises(ConfigError, match="graph.front_end"):
        PoseGraphSlam(override(cfg, {"graph": {"front_end": "gmapping"}}))
