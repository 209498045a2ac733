"""SLAM: the occupancy grid against known geometry, ghosts clearing, kiss-icp against truth."""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np
import pytest
from conftest import ROOT, corridor, make_map

from fireugv.config import LidarConfig, MappingConfig, OdometryConfig, SimConfig
from fireugv.demo import ScriptedDriver
from fireugv.errors import ConfigError
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec, block_all, block_any
from fireugv.mapping import (
    GroundTruthPose,
    KissIcpOdometry,
    OccupancyGrid,
    WheelOdometryPose,
    make_pose_estimator,
)
from fireugv.mapping.metrics import ate_rmse, map_agreement, rpe_rmse, true_occupancy_on
from fireugv.mapping.odometry import densify
from fireugv.sim.sensors import Lidar2D, LidarScan, OdometryReading, WheelOdometry
from fireugv.sim.world import World

CFG = MappingConfig(size=24.0)  # a smaller grid than the default: every map here fits
NO_FIRE = (np.zeros((0, 2)), np.zeros(0), np.zeros(0))


def scanning_world(data: dict, pose: Pose2, lidar_cfg: LidarConfig | None = None):
    world = World(make_map(data))
    world.reset(seed=0)
    world.set_fires(*NO_FIRE)
    world.place_robot(pose)
    lidar = Lidar2D(lidar_cfg or LidarConfig())
    lidar.reset(world)
    return world, lidar


def cells(grid: OccupancyGrid, xs, ys) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of the map-frame points ``xs x ys``."""
    gx, gy = np.meshgrid(xs, ys)
    rc, inside = grid.spec.world_to_cell(np.stack([gx.ravel(), gy.ravel()], axis=1))
    assert inside.all()
    return rc[:, 0], rc[:, 1]


def test_flat_cells_are_world_to_cell_of_the_inside_points():
    spec = OccupancyGrid(CFG).spec
    xy = np.random.default_rng(0).uniform(-14.0, 14.0, (2000, 2))  # some outside the 24 m grid
    xy[:3] = [[spec.origin_x, spec.origin_y], [-spec.origin_x, 0.0], [0.0, 1e9]]  # edges, far off
    rc, inside = spec.world_to_cell(xy)
    flat, inside_flat = spec.flat_cells(xy[:, 0], xy[:, 1])
    np.testing.assert_array_equal(inside_flat, inside)
    np.testing.assert_array_equal(flat, rc[inside, 0] * spec.width + rc[inside, 1])
    assert 0 < inside.sum() < len(xy)


@pytest.mark.parametrize("k", [1, 2, 3])
def test_block_pooling_is_any_and_all_over_the_coarsened_grids_blocks(k):
    spec = GridSpec(-1.0, 2.0, 0.05, 47, 31)  # neither side a multiple of 2 or 3
    mask = np.random.default_rng(k).random(spec.shape) < 0.3
    mask[: 3 * k, : 3 * k] = True  # some blocks all set, so that block_all has some True
    coarse = spec.coarsened(k)
    (h, w), axes = coarse.shape, (1, 3)
    blocks = mask[: h * k, : w * k].reshape(h, k, w, k)
    for pooled, want in ((block_any, blocks.any(axis=axes)), (block_all, blocks.all(axis=axes))):
        for m in (mask, mask.astype(np.uint8) * 255, np.pad(mask, ((0, 0), (0, 1)))[:, :-1]):
            got = pooled(m, k)  # bool, uint8 and a non-contiguous view
            assert got.dtype == bool and got.shape == coarse.shape
            np.testing.assert_array_equal(got, want)
    n_all, n_any = block_all(mask, k).sum(), block_any(mask, k).sum()
    assert 0 < n_all <= n_any < h * w and (n_all < n_any) == (k > 1)
    # the coarse cell of a fine cell's centre is the block that holds it
    rc = np.array([[2 * k + 1, 5 * k + k - 1]])
    assert (coarse.world_to_cell(spec.cell_to_world(rc))[0] == rc // k).all()


def test_grid_marks_wall_occupied_and_corridor_free():
    start = Pose2(5.0, 1.5, 0.0)  # the map frame: x along the corridor, y = 0 on its axis
    world, lidar = scanning_world(corridor(), start)
    grid = OccupancyGrid(CFG)
    for _ in range(3):
        grid.update(lidar.read(world), Pose2())
    world.close()
    occ, free = grid.occupied(), grid.free()
    # the inner faces of the long walls are at y = -1.425 and +1.425 in the map frame
    near = np.arange(-1.0, 1.0, 0.1) + 0.05  # beams 2 degrees apart hit every 10 cm cell there
    for face, outward in ((-1.425, -1), (1.425, 1)):
        r, c = cells(grid, near, [face + outward * 0.02])
        assert occ[r, c].all(), "the wall face is occupied"
    along = np.arange(-2.5, 2.5, 0.1) + 0.05  # past 2.9 m, beams 2 degrees apart miss cells
    r, c = cells(grid, along, np.arange(-1.25, 1.3, 0.1))
    assert free[r, c].all() and not occ[r, c].any(), "the corridor is free"
    r, c = cells(grid, along, [-1.9, 1.9])
    assert not grid.known()[r, c].any(), "nothing is known behind the walls"
    u8 = grid.as_uint8()
    assert u8.dtype == np.uint8 and u8[grid.occupied()].min() > 128 and u8[grid.free()].max() < 128
    assert (u8[~grid.known()] == 128).all()
    p = grid.probability()
    assert p.dtype == np.float32 and (p[occ] > 0.5).all() and (p[free] < 0.5).all()
    assert grid.log_odds.dtype == np.float32


def test_map_agrees_with_the_true_occupancy():
    start = Pose2(3.0, 1.2, 0.4)  # a rotated map frame: the comparison must undo it
    world, lidar = scanning_world(corridor(), start)
    grid = OccupancyGrid(CFG)
    for _ in range(3):
        grid.update(lidar.read(world), Pose2())
    truth = true_occupancy_on(grid.spec, start, world.true_occupancy(), world.spec.grid)
    world.close()
    agree = map_agreement(grid.occupied(), grid.known(), truth)
    assert agree["precision"] > 0.98, "every mapped wall cell is at a true wall"
    assert agree["recall"] > 0.85, "from one spot, beams 2 degrees apart miss some far wall cells"
    assert agree["iou"] > 0.85 and agree["accuracy"] > 0.95
    shifted = np.roll(grid.occupied(), 3, axis=0)  # a map 30 cm off does not match
    assert map_agreement(shifted, grid.known(), truth)["iou"] < 0.5


def test_cart_that_leaves_stops_being_occupied():
    data = corridor(carts=[{"path": [[6.75, 1.5], [8.75, 1.5]], "size": [0.8, 0.6], "speed": 0.0}])
    start = Pose2(4.5, 1.5, 0.0)
    world, lidar = scanning_world(data, start)
    cart = world.carts[0]
    cart.s = 0.0
    cart._place(0.0)  # near face at x = 6.35 world, 1.85 map frame (mid-cell)
    grid = OccupancyGrid(CFG)
    for _ in range(10):  # long enough to saturate at l_max
        grid.update(lidar.read(world), Pose2())
    r, c = cells(grid, [1.85], np.arange(-0.2, 0.2, 0.1) + 0.05)
    assert grid.occupied()[r, c].all(), "the cart is mapped"
    cart.s = 2.0
    cart._place(2.0)  # the cart drives 2 m on: its near face now at x = 3.85 map frame
    scans = 0
    while grid.occupied()[r, c].any():
        grid.update(lidar.read(world), Pose2())
        scans += 1
        assert scans <= 6, "the ghost clears within a few scans"
    world.close()
    assert scans <= math.ceil(CFG.l_max / -CFG.l_free) + 1
    assert grid.free()[r, c].all(), "seen through: free"
    r2, c2 = cells(grid, [3.85], [-0.15, 0.05])  # the cells the beams at 0 and -2 degrees hit
    assert grid.occupied()[r2, c2].all(), "the cart is mapped where it is now"


def test_max_range_beams_clear_but_do_not_mark_and_dropouts_are_ignored():
    n = 8
    angles = np.linspace(-math.pi, math.pi, n, endpoint=False).astype(np.float32)
    ranges = np.full(n, np.inf, dtype=np.float32)
    ranges[2] = np.nan  # a dropout: the beam at -pi/2
    scan = LidarScan(angles, ranges, 8.0)
    grid = OccupancyGrid(CFG)
    grid.update(scan, Pose2())
    assert not grid.occupied().any(), "no return: nothing marked"
    r, c = cells(grid, np.arange(0.3, 7.7, 0.5), [0.02])  # the beam straight ahead (angle 0)
    assert grid.free()[r, c].all(), "cleared along its whole length"
    r, c = cells(grid, [8.5, 9.5], [0.02])
    assert not grid.known()[r, c].any(), "nothing past the max range"
    r, c = cells(grid, [0.02], -np.arange(1.0, 7.5, 0.5))  # the dropout's direction
    assert not grid.known()[r, c].any(), "a dropout says nothing"
    ranges[4] = 3.0  # now one return, straight ahead
    grid.update(LidarScan(angles, ranges, 8.0), Pose2())
    r, c = cells(grid, [3.0 + 0.02], [0.02])
    assert grid.occupied()[r, c].all()
    assert grid.occupied().sum() == 1


def test_log_odds_stay_clamped():
    scan = LidarScan(np.zeros(1, np.float32), np.array([2.0], np.float32), 8.0)
    grid = OccupancyGrid(CFG)
    for _ in range(30):
        grid.update(scan, Pose2())
    assert grid.log_odds.max() == pytest.approx(CFG.l_max)
    assert grid.log_odds.min() == pytest.approx(CFG.l_min)


def test_densify_joins_surfaces_not_gaps():
    angles = np.radians([0.0, 2.0, 4.0, 30.0]).astype(np.float32)
    scan = LidarScan(angles, np.array([2.0, 2.0, np.nan, 2.0], np.float32), 8.0)
    pts = densify(scan, 0.01, 0.5)
    assert len(pts) > 3 + 5, "points added between the first two returns"
    assert np.allclose(np.hypot(*pts.T).min(), 2.0 * math.cos(math.radians(1.0)), atol=1e-3)
    angle = np.degrees(np.arctan2(pts[:, 1], pts[:, 0]))
    assert not ((angle > 3.0) & (angle < 29.0)).any(), "a 1 m gap is not bridged"


# ------------------------------------------------------------------------------ pose estimators
def rooms_map() -> dict:
    """A 12 x 7 m floor: a 3 m corridor along the south with two rooms off it through doorways."""
    walls = [
        {"from": [0, 0], "to": [12, 0]}, {"from": [12, 0], "to": [12, 7]},
        {"from": [12, 7], "to": [0, 7]}, {"from": [0, 7], "to": [0, 0]},
        {"from": [0, 3], "to": [2.5, 3]}, {"from": [3.5, 3], "to": [8, 3]},
        {"from": [9, 3], "to": [12, 3]}, {"from": [6, 3], "to": [6, 7]},
        {"from": [9.5, 5], "to": [10.5, 5], "thickness": 0.4},
    ]  # fmt: skip
    return corridor(walls=walls, fire_zones=[{"center": [3.0, 5.5], "size": [1, 1]}])


def drive(estimators, steps: int, odometry: OdometryConfig, seed: int = 1):
    """A scripted drive in ``rooms_map``; (N, 3) start-anchored paths: truth and each estimator's."""
    sim = dataclasses.replace(SimConfig(), odometry=odometry)
    world = World(make_map(rooms_map()), sim)
    lidar, wheels = Lidar2D(sim.lidar), WheelOdometry(sim.odometry)
    world.reset(seed=seed)
    world.set_fires(*NO_FIRE)
    world.place_robot(Pose2(1.5, 1.5, 0.3))
    lidar.reset(world)
    wheels.reset(world)
    start, driver = world.robot.pose, ScriptedDriver(np.random.default_rng(seed))
    for e in estimators:
        e.reset()
    truth, paths = [], [[] for _ in estimators]
    scan, reading = lidar.read(world), wheels.read(world)
    for k in range(steps + 1):
        truth.append(start.between(world.robot.pose).as_array())
        for e, path in zip(estimators, paths):
            path.append(e.update(scan, reading, world.robot.pose).as_array())
        if k < steps:
            world.step(driver.act(scan, None))
            scan, reading = lidar.read(world), wheels.read(world)
    world.close()
    return np.array(truth), [np.array(p) for p in paths]


DRIFTY = OdometryConfig(
    trans_noise=0.05, rot_noise=0.1, rot_per_trans_noise=0.05, scale_bias_std=0.05
)


def yaw_error_deg(est, truth):
    return np.degrees(np.abs((est[:, 2] - truth[:, 2] + np.pi) % (2 * np.pi) - np.pi))


def test_kiss_icp_tracks_a_drive_within_centimetres():
    kiss, wheels, oracle = KissIcpOdometry(CFG), WheelOdometryPose(CFG), GroundTruthPose(CFG)
    truth, (est, odo, gt) = drive([kiss, wheels, oracle], 120, OdometryConfig())
    assert np.sum(np.hypot(*np.diff(truth[:, :2], axis=0).T)) > 8.0, "the drive goes somewhere"
    err = np.hypot(*(est[:, :2] - truth[:, :2]).T)
    assert ate_rmse(est, truth) < 0.05 and err.max() < 0.08, "within a few cm all the way"
    assert yaw_error_deg(est, truth).max() < 1.0, "within a degree"
    assert ate_rmse(odo, truth) > 2 * ate_rmse(est, truth)
    assert kiss.fallbacks == 0
    np.testing.assert_allclose(gt, truth, atol=1e-9)


def test_kiss_icp_beats_strongly_drifting_wheel_odometry():
    # the prior told how bad these wheels are (five times the default noise)
    cfg = dataclasses.replace(CFG, prior_trans_std=0.1, prior_rot_std=0.15, prior_rot_per_m=0.1)
    kiss, wheels = KissIcpOdometry(cfg), WheelOdometryPose(cfg)
    truth, (est, odo) = drive([kiss, wheels], 120, DRIFTY)
    assert ate_rmse(odo, truth) > 0.5, "the wheels alone drift off"
    assert ate_rmse(est, truth) < 0.15 and ate_rmse(odo, truth) > 5 * ate_rmse(est, truth)
    assert yaw_error_deg(est, truth).max() < 1.5 < yaw_error_deg(odo, truth).max()
    assert rpe_rmse(est, truth)[1] < rpe_rmse(odo, truth)[1]


def test_kiss_icp_follows_the_wheels_on_a_scan_with_too_few_returns():
    kiss = KissIcpOdometry(CFG)
    angles = np.linspace(-math.pi, math.pi, 180, endpoint=False).astype(np.float32)
    blind = LidarScan(angles, np.full(180, np.inf, np.float32), 8.0)
    step = Pose2(0.2, 0.0, 0.1)
    pose = kiss.update(blind, OdometryReading(Pose2(), Pose2(), 0.0, 0.0))
    pose = kiss.update(blind, OdometryReading(step, step, 0.8, 0.4))
    assert pose.as_array() == pytest.approx(step.as_array()) and kiss.fallbacks == 2
    assert kiss.label == "kiss-icp"


def test_ground_truth_mode_returns_truth_and_is_labelled():
    gt = make_pose_estimator(dataclasses.replace(CFG, pose="ground_truth"))
    assert isinstance(gt, GroundTruthPose) and "ground-truth" in gt.label and "oracle" in gt.label
    scan = LidarScan(np.zeros(1, np.float32), np.full(1, np.inf, np.float32), 8.0)
    still = OdometryReading(Pose2(), Pose2(), 0.0, 0.0)
    start, later = Pose2(2.0, 1.0, 0.5), Pose2(3.0, 2.0, -0.5)
    assert gt.update(scan, still, start) == Pose2()
    assert gt.update(scan, still, later) == start.between(later)
    with pytest.raises(ValueError, match="true_pose"):
        gt.update(scan, still)
    gt.reset()
    assert gt.update(scan, still, later) == Pose2(), "a new episode anchors at its own start"
    assert isinstance(make_pose_estimator(CFG), KissIcpOdometry)
    with pytest.raises(ConfigError, match="mapping.pose"):
        make_pose_estimator(dataclasses.replace(CFG, pose="gmapping"))


def test_bench_slam_runs_small(tmp_path):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import bench_slam

    res = bench_slam.run(maps=ROOT / "tests" / "data" / "box_room.yaml", steps=8, pin=False,
                         mapping={"size": 24.0})  # fmt: skip
    (row,) = res["per_map"].values()
    assert set(row["modes"]) == {"kiss_icp", "pose_graph", "point_to_line", "wheel_odometry",
                                 "ground_truth"}
    for m in row["modes"].values():
        for key in ("label", "ate_m", "rpe_trans_m", "rpe_rot_deg", "iou", "precision", "recall",
                    "accuracy", "odometry_ms", "grid_ms"):  # fmt: skip
            assert key in m
    assert row["modes"]["ground_truth"]["ate_m"] == pytest.approx(0.0, abs=1e-9)
    assert set(res["mean"]) == set(row["modes"])
    text = bench_slam.table(res)
    assert "ground-truth pose (oracle)" in text and "| **mean** | kiss-icp |" in text
    out, md = tmp_path / "b.json", tmp_path / "b.md"
    bench_slam.main(["--part", "short", "--maps", str(ROOT / "tests" / "data" / "box_room.yaml"),
                     "--steps", "3", "--all-cores", "--set", "size=24", "--json", str(out),
                     "--md", str(md)])  # fmt: skip
    assert '"steps": 3' in out.read_text() and "| map | pose |" in md.read_text()
