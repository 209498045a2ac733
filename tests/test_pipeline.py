"""Raw sensors -> SLAM and fusion -> observation, wired end to end (what the env will do)."""

from __future__ import annotations

import numpy as np
from conftest import ROOT

from fireugv.config import MappingConfig, ObservationConfig, PerceptionConfig, SimConfig
from fireugv.mapping.estimators import make_pose_estimator
from fireugv.mapping.occupancy import OccupancyGrid
from fireugv.observation import ObservationBuilder
from fireugv.perception.detector import make_detector
from fireugv.perception.heat_grid import HeatGrid
from fireugv.perception.registration import ThermalRegistration
from fireugv.sim.mapfile import load_map
from fireugv.sim.sensors import Lidar2D, RgbdCamera, ThermalCamera, WheelOdometry
from fireugv.sim.world import World

MAP = ROOT / "maps" / "train" / "corridor_a.yaml"


def episode(seed: int, steps: int = 40):
    cfg = SimConfig()
    world = World(load_map(MAP), cfg)
    truth = world.reset(seed=seed)
    lidar, cam, th, wheel = (
        Lidar2D(cfg.lidar),
        RgbdCamera(cfg.camera),
        ThermalCamera(cfg.thermal),
        WheelOdometry(cfg.odometry),
    )
    for s in (lidar, cam, th, wheel):
        s.reset(world)
    mcfg = MappingConfig()
    pose_est, occ = make_pose_estimator(mcfg), OccupancyGrid(mcfg)
    pose_est.reset()
    heat = HeatGrid(PerceptionConfig(), occ.spec)
    det = make_detector(PerceptionConfig())
    builder = ObservationBuilder(ObservationConfig())
    actions = np.random.default_rng(seed).choice(5, size=steps, p=[0.6, 0.15, 0.15, 0.05, 0.05])
    out = []
    for a in actions:
        truth = world.step(int(a))
        scan, odom = lidar.read(world), wheel.read(world)
        pose = pose_est.update(scan, odom)
        occ.update(scan, pose)
        rgb, t = cam.read(world), th.read(world)
        temp, _ = ThermalRegistration.from_frames(rgb, t).register(t.temperature_c, rgb.depth_m)
        heat.update(det.detect(rgb.rgb, temp), rgb.depth_m, rgb.intrinsics, rgb.extrinsics, pose)
        out.append(builder.build(occ.as_uint8(), heat.as_uint8(), occ.spec, pose, (odom.v, odom.w)))
    world.close()
    return out, pose, truth


def test_observation_is_deterministic_for_a_seed():
    a, pose_a, _ = episode(3)
    b, pose_b, _ = episode(3)
    for oa, ob in zip(a, b):
        np.testing.assert_array_equal(oa.occupancy, ob.occupancy)
        np.testing.assert_array_equal(oa.heat, ob.heat)
        np.testing.assert_array_equal(oa.velocity, ob.velocity)
    assert pose_a == pose_b
    c, _, _ = episode(4)
    assert any((oa.occupancy != oc.occupancy).any() for oa, oc in zip(a, c))


def test_observation_has_walls_and_free_space_after_a_drive():
    obs, _, _ = episode(1, steps=25)
    last = obs[-1]
    assert (last.occupancy > 200).sum() > 20, "walls mapped"
    assert (last.occupancy < 60).sum() > 200, "free space mapped"
    assert last.occupancy.shape == (64, 64) and last.occupancy.dtype == np.uint8
