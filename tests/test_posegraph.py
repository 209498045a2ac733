"""Loop closure: ICP verification, Scan Context, the pose graph, the estimator, noise fitting."""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from fireugv.config import MappingConfig, PoseGraphConfig, SimConfig
from fireugv.demo import ScriptedDriver
from fireugv.geometry import Pose2
from fireugv.mapping import OccupancyGrid, PoseGraphSlam, make_pose_estimator
from fireugv.mapping.loops import ScanContext, icp_2d, voxel_down
from fireugv.mapping.noise import GENERIC_WHEELS, fit_wheel_noise, robot_profile
from fireugv.mapping.posegraph import CHI2_3DOF_999, PoseGraph
from fireugv.sim.mapfile import load_map
from fireugv.sim.sensors import Lidar2D, WheelOdometry
from fireugv.sim.world import World
from fireugv.types import LidarScan

ROOT = Path(__file__).resolve().parents[1]
LOOP_MAP = ROOT / "maps" / "examples" / "ros_loop_20x14.yaml"
GRAPH = PoseGraphConfig()


def wall(a, b, step=0.03):
    """(k, 2) points along the segment a-b."""
    n = max(2, int(np.hypot(b[0] - a[0], b[1] - a[1]) / step))
    return np.linspace(a, b, n)


def corridor(gaps_north, gaps_south, half_width=1.0, length=6.0, gap=1.0):
    """A corridor along x through the origin, its walls broken by doorways centred at the gaps."""
    x = np.arange(-length, length, 0.03)

    def side(y, gaps):
        keep = np.all([np.abs(x - g) > gap / 2 for g in gaps], axis=0) if gaps else np.ones_like(x, bool)
        return np.stack([x[keep], np.full(keep.sum(), y)], axis=1)

    return np.concatenate([side(half_width, gaps_north), side(-half_width, gaps_south)])


# ---------------------------------------------------------------------- ICP verification
def test_icp_recovers_a_known_offset_with_full_fitness():
    rng = np.random.default_rng(0)
    room = np.concatenate([wall((-4, -2), (4, -2)), wall((4, -2), (4, 1)), wall((4, 2), (-4, 2)),
                           wall((-4, 2), (-4, -2)), wall((1, 0), (2, 0.5))])  # fmt: skip
    true = Pose2(0.3, -0.2, 0.12)
    source = true.inverse().transform(room) + rng.normal(0, 0.01, room.shape)
    m = icp_2d(source, room, Pose2())
    assert m.pose.x == pytest.approx(0.3, abs=0.01) and m.pose.y == pytest.approx(-0.2, abs=0.01)
    assert m.pose.yaw == pytest.approx(0.12, abs=0.005)
    assert m.fitness > 0.95 and m.rmse < 0.02
    assert np.linalg.eigvalsh(m.information).min() > 0  # a room fixes every direction


def test_two_similar_corridors_pass_icp_but_fail_the_graph_gate():
    """Same width, doorways elsewhere: ICP's fitness cannot tell the corridors apart (wall matches
    wall), so verification also asks the graph whether the robot can be there: it cannot."""
    a = corridor(gaps_north=[-3.0, 2.0], gaps_south=[0.5])
    b = corridor(gaps_north=[-1.0], gaps_south=[-4.0, 3.5])
    look_alike = icp_2d(b, a, Pose2(0.2, 0.05, 0.02))
    rng = np.random.default_rng(1)
    shifted = Pose2(0.25, 0.03, 0.02)
    same = icp_2d(shifted.inverse().transform(a) + rng.normal(0, 0.01, a.shape), a, Pose2())
    assert same.fitness > look_alike.fitness >= GRAPH.min_fitness
    assert same.rmse <= GRAPH.max_rmse
    # the odometry: down corridor a (12 m), across (4 m), back along corridor b
    g = PoseGraph()
    g.add_node(Pose2())
    legs = [Pose2(1.0, 0.0, 0.0)] * 12 + [Pose2(0.0, 0.0, math.pi / 2)] + [Pose2(1.0, 0.0, 0.0)] * 4
    for z in legs + [Pose2(0.0, 0.0, math.pi / 2)] + [Pose2(1.0, 0.0, 0.0)] * 12:
        g.add_odometry(z, info(0.01, 0.005))
    k = len(g.poses) - 1
    cov = np.linalg.inv(look_alike.information + 1e-9 * np.eye(3))
    cov += np.diag(np.square(GRAPH.loop_min_std))
    claim = Pose2(look_alike.pose.x, look_alike.pose.y, math.pi + look_alike.pose.yaw)  # "in a"
    assert g.mahalanobis(0, k, claim, cov) > CHI2_3DOF_999
    truth = g.poses[0].between(g.poses[k])  # where the odometry puts b's end: 4 m across
    assert g.mahalanobis(0, k, truth, cov) <= CHI2_3DOF_999


def test_a_corridor_match_carries_no_information_along_the_corridor():
    a = corridor([], [])
    m = icp_2d(a + [0.0, 0.02], a, Pose2())
    cov_free = np.linalg.eigh(m.information)
    along = abs(cov_free.eigenvectors[:, 0] @ [1.0, 0.0, 0.0])  # the least-informed direction
    assert along > 0.99
    assert cov_free.eigenvalues[0] < 1e-3 * cov_free.eigenvalues[1]


def test_scan_context_finds_the_heading_between_two_views_of_a_place():
    room = np.concatenate([wall((-4, -2), (4, -2)), wall((4, -2), (4, 1)), wall((4, 2), (-4, 2)),
                           wall((-4, 2), (-4, -2)), wall((1, 0), (2, 0.5))])  # fmt: skip
    sc = ScanContext()
    stored = np.stack([sc.describe(room), sc.describe(corridor([], []))])
    yaw = 0.6
    query = Pose2(0.0, 0.0, yaw).inverse().transform(room)  # the room seen from a turned robot
    sim, est = sc.match(sc.describe(query), stored)
    assert sim[0] > sim[1] and sim[0] > 0.6
    assert abs(math.remainder(est[0] - yaw, 2 * math.pi)) <= 2 * math.pi / sc.sectors


def test_voxel_down_keeps_one_point_per_cell():
    pts = np.array([[0.01, 0.01], [0.02, 0.03], [0.35, 0.35], [0.36, 0.37]])
    assert len(voxel_down(pts, 0.1)) == 2


# ---------------------------------------------------------------------- the pose graph
def info(std_t, std_r):
    return np.diag([std_t**-2, std_t**-2, std_r**-2])


def square_loop(graph: PoseGraph, side=10, step=1.0, yaw_bias=0.0):
    """Odometry round a square (``side`` steps a side, a left turn at each corner), every step's
    heading off by ``yaw_bias``: the true poses."""
    truth = [Pose2()]
    graph.add_node(Pose2())
    for k in range(4 * side):
        turn = math.pi / 2 if (k + 1) % side == 0 else 0.0
        z = Pose2(step, 0.0, turn)
        truth.append(truth[-1].compose(z))
        graph.add_odometry(Pose2(step, 0.0, turn + yaw_bias), info(0.02, 0.02))
    return truth


def test_the_pose_graph_corrects_an_injected_drift():
    g = PoseGraph()
    truth = square_loop(g, yaw_bias=math.radians(0.3))
    n = len(truth) - 1
    before = math.hypot(g.poses[n].x - truth[n].x, g.poses[n].y - truth[n].y)
    z = truth[0].between(truth[n])  # the loop: back at the start
    assert g.mahalanobis(0, n, z, np.eye(3) * 1e-4) <= CHI2_3DOF_999  # odometry allows it
    edge = g.add_edge(0, n, z, info(0.01, 0.005), robust=True)
    g.optimize()
    err = [math.hypot(p.x - t.x, p.y - t.y) for p, t in zip(g.poses, truth)]
    assert before > 1.0
    assert max(err) < 0.25 * before
    assert g.residual(edge) < CHI2_3DOF_999


def test_a_loop_the_odometry_cannot_explain_fails_the_gate():
    """Two identical corridors 10 m apart: ICP matches them, the graph's uncertainty does not allow
    the robot to be back where it started."""
    g = PoseGraph()
    g.add_node(Pose2())
    for _ in range(20):
        g.add_odometry(Pose2(0.5, 0.0, 0.0), info(0.01, 0.002))
    assert g.mahalanobis(0, 20, Pose2(0.0, 0.0, 0.0), np.eye(3) * 1e-4) > CHI2_3DOF_999
    assert g.mahalanobis(0, 20, Pose2(10.05, 0.0, 0.0), np.eye(3) * 1e-4) <= CHI2_3DOF_999


def test_chain_covariance_grows_with_the_chain_and_sideways_with_heading():
    g = PoseGraph()
    g.add_node(Pose2())
    for _ in range(10):
        g.add_odometry(Pose2(1.0, 0.0, 0.0), info(0.01, 0.01))
    c5, c10 = g.chain_covariance(0, 5), g.chain_covariance(0, 10)
    assert np.all(np.diag(c10) > np.diag(c5))
    assert c10[1, 1] > c10[0, 0]  # heading error swings the far end sideways


# ---------------------------------------------------------------------- the estimator
def test_pose_graph_is_chosen_by_mapping_pose_and_counts_nothing_without_loops():
    est = make_pose_estimator(MappingConfig(pose="pose_graph"))
    assert isinstance(est, PoseGraphSlam) and est.revision == 0
    assert est.label == "kiss-icp + pose graph"


def test_laps_of_a_loop_close_it_and_cut_the_long_relation_error():
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import bench_slam

    r = bench_slam.lap_drive(LOOP_MAP, 1.4, 4.0, MappingConfig(size=40.0),
                             modes=("pose_graph", "kiss_icp", "pose_graph_p2l"))  # fmt: skip
    pg, kiss, p2l = (r["modes"][m] for m in ("pose_graph", "kiss_icp", "pose_graph_p2l"))
    assert p2l["label"] == "point-to-line ICP + pose graph" and p2l["loops_accepted"] >= 1
    assert p2l["long_trans_mean_m"] < kiss["long_trans_mean_m"] / 2
    assert pg["loops_accepted"] >= 1
    assert pg["loops_gated"] >= 1  # corridor stretches that look alike were proposed, ruled out
    assert pg["long_n"] > 0 and pg["long_trans_mean_m"] < kiss["long_trans_mean_m"] / 2
    assert pg["short_trans_mean_m"] < 1.5 * kiss["short_trans_mean_m"]


def test_the_grid_rebuilt_from_scan_poses_equals_the_grid_drawn_scan_by_scan():
    cfg = MappingConfig(size=20.0)
    rng = np.random.default_rng(0)
    a = np.linspace(-math.pi, math.pi, 90, endpoint=False).astype(np.float32)
    pairs = [(LidarScan(a, rng.uniform(1, 6, 90).astype(np.float32), 8.0),
              Pose2(0.1 * k, 0.05 * k, 0.1 * k)) for k in range(5)]  # fmt: skip
    one, two = OccupancyGrid(cfg), OccupancyGrid(cfg)
    for scan, pose in pairs:
        one.update(scan, pose)
    two.update(*pairs[0])
    two.rebuild(pairs)
    np.testing.assert_array_equal(one.log_odds, two.log_odds)
    np.testing.assert_array_equal(one.as_uint8(), two.as_uint8())


def test_the_env_runs_with_the_pose_graph():
    import gymnasium as gym

    import fireugv  # noqa: F401  (registers FireUGV-v0)

    env = gym.make("FireUGV-v0", maps=str(ROOT / "maps" / "train" / "corridor_a.yaml"),
                   pose="pose_graph")  # fmt: skip
    env.reset(seed=0)
    for _ in range(15):
        env.step(0)
    assert env.unwrapped.pose_est.label == "kiss-icp + pose graph"
    assert len(env.unwrapped.pose_est.scan_poses()) == 16
    env.close()


# ---------------------------------------------------------------------- noise models
def drive_readings(noise: float, steps: int = 160, seed: int = 0):
    """(scan, odometry) pairs of a scripted drive with wheels ``noise`` times the simulator's."""
    base = SimConfig()
    o = base.odometry
    sim = dataclasses.replace(base, odometry=dataclasses.replace(
        o, trans_noise=o.trans_noise * noise, rot_noise=o.rot_noise * noise,
        rot_per_trans_noise=o.rot_per_trans_noise * noise))  # fmt: skip
    world = World(load_map(ROOT / "maps" / "train" / "rooms_a.yaml"), sim)
    lidar, wheels = Lidar2D(sim.lidar), WheelOdometry(sim.odometry)
    world.reset(seed=seed)
    lidar.reset(world)
    wheels.reset(world)
    driver = ScriptedDriver(np.random.default_rng(seed))
    out = [(lidar.read(world), wheels.read(world))]
    for _ in range(steps):
        world.step(driver.act(out[-1][0], None))
        out.append((lidar.read(world), wheels.read(world)))
    world.close()
    return out


def test_the_fitted_wheel_noise_tells_noisy_wheels_from_good_ones():
    cfg = MappingConfig(size=40.0)
    good = fit_wheel_noise(drive_readings(1.0), cfg)["mapping"]
    bad = fit_wheel_noise(drive_readings(5.0), cfg)["mapping"]
    assert bad["prior_trans_std"] > 2 * good["prior_trans_std"]
    assert bad["prior_rot_std"] > 2 * good["prior_rot_std"]
    assert 0.005 < good["prior_trans_std"] < 0.06  # the simulator's 0.02, plus ICP's own error


def test_the_default_robot_profile_is_not_the_simulators():
    cfg = robot_profile(MappingConfig(), None)
    assert cfg.prior_trans_std == GENERIC_WHEELS["prior_trans_std"] > 2 * SimConfig().odometry.trans_noise
    mine = robot_profile(MappingConfig(), {"mapping": {"prior_trans_std": 0.07}})
    assert mine.prior_trans_std == 0.07


def test_finish_optimises_only_when_a_loop_edge_was_added():
    est = PoseGraphSlam(MappingConfig(size=20.0))
    a = np.linspace(-math.pi, math.pi, 90, endpoint=False).astype(np.float32)
    r = (3.0 / np.maximum(np.abs(np.cos(a)), np.abs(np.sin(a)))).astype(np.float32)  # a square room
    from fireugv.types import OdometryReading

    for _ in range(3):
        est.update(LidarScan(a, r, 8.0), OdometryReading(Pose2(), Pose2(), 0.0, 0.0))
    est.finish()
    assert est.revision == 0 and len(est.trajectory()) == 3


def test_the_loop_edge_diagnostic_runs_on_a_short_drive(capsys):
    import runpy

    main = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "loop_edges.py"))["main"]
    main(["--map", str(LOOP_MAP), "--laps", "1.3", "--laser", "360"])
    out = capsys.readouterr().out
    assert "loops accepted" in out and "loop edges: translation error" in out
    assert "odometry edges: heading error summed" in out
