"""RGB-thermal registration, the fire detectors and the heat grid on constructed scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import corridor, make_map

from fireugv.config import PerceptionConfig, SimConfig
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.perception.detector import MODES, make_detector
from fireugv.perception.heat_grid import HeatGrid
from fireugv.perception.registration import ThermalRegistration
from fireugv.sim.sensors import RgbdCamera, ThermalCamera
from fireugv.sim.world import World

RADIATOR = {"center": [7.0, 2.85], "size": [1.0, 0.12], "temperature": 75.0, "height": 0.8}
FIRE = (7.6, 1.6)


@pytest.fixture
def scene():
    """A fire and a radiator both in view, 2-3 m ahead."""
    cfg = SimConfig()
    w = World(make_map(corridor(heat_sources=[RADIATOR])), cfg)
    w.reset(seed=0)
    w.set_fires(np.array([FIRE]), np.array([0.3]), np.array([0.5]))
    w.place_robot(Pose2(4.8, 1.0, 0.45))
    cam, th = RgbdCamera(cfg.camera), ThermalCamera(cfg.thermal)
    cam.reset(w)
    th.reset(w)
    yield w, cam, th
    w.close()


def frames(w, cam, th):
    f, t = cam.read(w), th.read(w)
    temp, valid = ThermalRegistration.from_frames(f, t).register(t.temperature_c, f.depth_m)
    return f, temp, valid


def test_registration_identity_and_real_mount(scene):
    K = np.array([[40.0, 0, 32], [0, 40.0, 24], [0, 0, 1]])
    img = np.random.default_rng(0).random((48, 64)).astype(np.float32)
    reg = ThermalRegistration(K, np.eye(4), K, np.eye(4), (48, 64))
    out, valid = reg.register(img, np.full((48, 64), 3.0, np.float32))
    np.testing.assert_allclose(out, img, atol=1e-5)
    assert valid.all()
    # with the real 4 cm offset and other intrinsics the hot blob lands on the fire's RGB pixels
    w, cam, th = scene
    f, temp, valid = frames(w, cam, th)
    fire = f.segmentation == w.fire_bodies[0]
    hot = temp > 150
    iou = (fire & hot).sum() / (fire | hot).sum()
    assert iou > 0.6, iou
    # registering with the wrong (identity) mounting misplaces it
    t = th.read(w)
    naive = ThermalRegistration(
        f.intrinsics, f.extrinsics, f.intrinsics, f.extrinsics, f.depth_m.shape
    )
    wrong, _ = naive.register(
        np.asarray(__import__("cv2").resize(t.temperature_c, (64, 48))), f.depth_m
    )
    assert ((fire & (wrong > 150)).sum() / (fire | (wrong > 150)).sum()) < iou


def test_fused_detects_fire_not_radiator_thermal_only_is_fooled(scene):
    w, cam, th = scene
    f, temp, _ = frames(w, cam, th)
    fire, rad = f.segmentation == w.fire_bodies[0], f.segmentation == w.heat_bodies[0]
    assert fire.sum() > 30 and rad.sum() > 30
    det = {m: make_detector(PerceptionConfig(mode=m)).detect(f.rgb, temp) > 0.5 for m in MODES}
    assert det["fused"][fire].mean() > 0.8 and det["fused"][rad].mean() < 0.05
    assert det["thermal_only"][rad].mean() > 0.3, "thermal alone sprays radiators"
    assert det["rgb_only"][fire].mean() > 0.8 and det["rgb_only"][rad].mean() < 0.05
    assert not det["none"].any()
    # in heavy smoke colour is gone: rgb_only goes blind, fused still sees the fire, not the radiator
    w.smoke.density[:] = 0.8 * w.smoke.open
    f, temp, _ = frames(w, cam, th)
    det = {m: make_detector(PerceptionConfig(mode=m)).detect(f.rgb, temp) > 0.5 for m in MODES}
    assert det["rgb_only"][fire].mean() < 0.1
    assert det["fused"][fire].mean() > 0.7 and det["fused"][rad].mean() < 0.05


def test_unknown_mode_is_an_error():
    with pytest.raises(ValueError, match="perception.mode: expected one of fused"):
        make_detector(PerceptionConfig(mode="radar"))


def cell_prob(grid, xy):
    (r, c), _ = grid.spec.world_to_cell(np.array(xy))
    return grid.probability()[r, c]


def near_max(grid, xy, radius=0.4):
    xs, ys = grid.spec.cell_centers()
    m = np.hypot(xs[None, :] - xy[0], ys[:, None] - xy[1]) <= radius
    return grid.probability()[m].max()


def test_heat_grid_remembers_fire_not_radiator_and_fades_when_out(scene):
    w, cam, th = scene
    spec = GridSpec(0.0, 0.0, 0.1, 100, 30)  # the world frame (a ground-truth pose here)
    grid = HeatGrid(PerceptionConfig(), spec)
    det = make_detector(PerceptionConfig())
    assert near_max(grid, FIRE) < 0.5

    def look(n):
        for _ in range(n):
            f, temp, _ = frames(w, cam, th)
            grid.update(
                det.detect(f.rgb, temp), f.depth_m, f.intrinsics, f.extrinsics, w.robot.pose
            )

    look(3)
    assert near_max(grid, FIRE) > 0.75, "the fire's true cell is hot"
    assert near_max(grid, RADIATOR["center"], 0.3) < 0.5, "the radiator is not"
    hot = np.argwhere(grid.probability() > 0.5)
    far = np.hypot(*(spec.cell_to_world(hot) - FIRE).T).max()
    assert far < 0.3 + 0.3, "heat lands at the fire, not around it"
    # looking away, the fire is remembered
    w.place_robot(Pose2(4.8, 1.0, math.pi))
    look(3)
    assert near_max(grid, FIRE) > 0.75
    # looking back after it is out, it fades
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    w.place_robot(Pose2(4.8, 1.0, 0.45))
    look(4)
    assert near_max(grid, FIRE) < 0.5


def test_heat_grid_takes_missing_depth_as_no_return_and_rejects_a_nan_probability(scene):
    w, cam, th = scene
    spec = GridSpec(0.0, 0.0, 0.1, 100, 30)
    det = make_detector(PerceptionConfig())
    f, temp, _ = frames(w, cam, th)
    prob = det.detect(f.rgb, temp)
    whole, holed = HeatGrid(PerceptionConfig(), spec), HeatGrid(PerceptionConfig(), spec)
    whole.update(prob, f.depth_m, f.intrinsics, f.extrinsics, w.robot.pose)
    depth = f.depth_m.copy()
    depth[:, : depth.shape[1] // 2] = np.nan  # the left half has no depth
    holed.update(prob, depth, f.intrinsics, f.extrinsics, w.robot.pose)
    assert np.isfinite(holed.log_odds).all()
    assert 0 < holed.searched.sum() < whole.searched.sum(), "the right half still votes"
    assert not (holed.searched & ~whole.searched).any(), "no vote lands off the real view"
    prob = prob.copy()
    prob[3, 4] = np.nan
    with pytest.raises(ValueError, match="1 non-finite pixels"):
        holed.update(prob, f.depth_m, f.intrinsics, f.extrinsics, w.robot.pose)
    assert np.isfinite(holed.log_odds).all(), "nothing was written"


def test_heat_grid_prior_remembers_where_the_camera_has_looked(scene):
    """With ``l_prior`` above ``l_min``: unseen floor is faint heat, floor in view drops to 0 and is
    marked searched, ``new_searched`` counts only first looks, and ``reset`` forgets it all."""
    w, cam, th = scene
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    spec = GridSpec(0.0, 0.0, 0.1, 100, 30)
    cfg = PerceptionConfig(l_prior=-1.4)
    grid, det = HeatGrid(cfg, spec), make_detector(cfg)
    prior_u8 = grid.as_uint8()[0, 0]
    assert prior_u8 == round(0.6 * 255 / 6.0) and not grid.searched.any()

    def look():
        f, temp, _ = frames(w, cam, th)
        grid.update(det.detect(f.rgb, temp), f.depth_m, f.intrinsics, f.extrinsics, w.robot.pose)

    look()
    first = grid.new_searched
    assert first == grid.searched.sum() > 100, "the floor ahead is searched"
    xs, ys = spec.cell_centers()
    ahead = grid.searched & (xs[None, :] > 5.5)  # ahead of the robot at x 4.8, facing +x
    behind = np.broadcast_to(xs[None, :] < 4.0, spec.shape)
    assert ahead.any() and not (grid.searched & behind).any(), "only what is in view"
    assert (grid.as_uint8()[grid.searched] < prior_u8).all(), "searched floor is cooler"
    assert (grid.as_uint8()[behind] == prior_u8).all(), "unseen floor keeps the prior"
    look()
    assert grid.new_searched < first / 10, "a second look at the same view finds little new"
    grid.reset()
    assert not grid.searched.any() and (grid.as_uint8() == prior_u8).all()
    # the default prior is l_min: unseen and seen-clear are the same 0, as before
    assert HeatGrid(PerceptionConfig(), spec).as_uint8().max() == 0
    with pytest.raises(ValueError, match="l_prior"):
        HeatGrid(PerceptionConfig(l_prior=0.5), spec)
