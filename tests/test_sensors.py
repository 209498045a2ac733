"""Raw sensors against known geometry: LiDAR ranges, depth, thermal vs RGB, smoke, odometry."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pybullet as p
import pytest
from conftest import corridor, make_map

from fireugv.config import CameraConfig, LidarConfig, OdometryConfig, ThermalConfig
from fireugv.errors import ConfigError
from fireugv.geometry import Pose2
from fireugv.sim.sensors import Lidar2D, RgbdCamera, ThermalCamera, WheelOdometry, fill_zbuf
from fireugv.sim.world import World
from fireugv.types import Action

BOX = (0.075, 9.925, 0.075, 2.925)  # inner faces of the corridor


def expected_ranges(x, y, yaw, angles):
    d = np.stack([np.cos(yaw + angles), np.sin(yaw + angles)], axis=1)
    with np.errstate(divide="ignore"):
        tx = np.where(d[:, 0] > 0, (BOX[1] - x) / d[:, 0], (BOX[0] - x) / d[:, 0])
        ty = np.where(d[:, 1] > 0, (BOX[3] - y) / d[:, 1], (BOX[2] - y) / d[:, 1])
    return np.minimum(np.abs(tx), np.abs(ty))


@pytest.fixture
def world():
    w = World(make_map(corridor()))
    w.reset(seed=0)
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    w.place_robot(Pose2(5.0, 1.5, 0.3))
    yield w
    w.close()


def test_lidar_matches_geometry_exactly_without_noise(world):
    lidar = Lidar2D(LidarConfig(noise_std=0.0, dropout=0.0, max_range=20.0))
    lidar.reset(world)
    scan = lidar.read(world)
    want = expected_ranges(5.0, 1.5, 0.3, scan.angles_rad.astype(np.float64))
    np.testing.assert_allclose(scan.ranges_m, want, atol=2e-3)
    pts = Pose2(5.0, 1.5, 0.3).transform(scan.points())
    assert pts[:, 0].min() > 0.07 and pts[:, 0].max() < 9.93


def test_lidar_noise_dropout_and_max_range(world):
    cfg = LidarConfig(noise_std=0.02, dropout=0.2, max_range=4.0)
    lidar = Lidar2D(cfg)
    lidar.reset(world)
    scan = lidar.read(world)
    want = expected_ranges(5.0, 1.5, 0.3, scan.angles_rad.astype(np.float64))
    dropped = np.isnan(scan.ranges_m)
    assert 0.1 < dropped.mean() < 0.3
    far = want > cfg.max_range + 0.1
    assert np.isinf(scan.ranges_m[far & ~dropped]).all(), "no return past max range"
    ok = ~dropped & ~far & (want < cfg.max_range - 0.1)
    err = scan.ranges_m[ok] - want[ok]
    assert np.abs(err).max() < 5 * cfg.noise_std
    assert 0.5 * cfg.noise_std < err.std() < 1.5 * cfg.noise_std


def test_camera_one_render_gives_rgb_depth_segmentation(world):
    cam = RgbdCamera(CameraConfig(pitch_deg=0.0, noise_std=0.0))
    cam.reset(world)
    world.place_robot(Pose2(5.0, 1.5, 0.0))
    f = cam.read(world)
    h, w = f.depth_m.shape
    assert f.rgb.shape == (h, w, 3) and f.rgb.dtype == np.uint8
    assert f.depth_m[h // 2, w // 2] == pytest.approx(BOX[1] - 5.0 - 0.22, abs=0.03)
    assert set(np.unique(f.segmentation)) <= set(world.wall_bodies) | {
        world.floor,
        world.ceiling,
        -1,
    }
    assert world.wall_bodies[0] in set(np.unique(f.segmentation))


def test_zbuf_holes_are_filled_exactly_on_a_wall_and_rows_without_a_return_are_far(world):
    cam = RgbdCamera(CameraConfig(pitch_deg=0.0, noise_std=0.0))
    cam.reset(world)
    world.place_robot(Pose2(5.0, 1.5, 0.0))
    T = cam.cam.world_pose(world)
    eye, fwd, up = T[:3, 3], T[:3, 2], -T[:3, 1]
    view = p.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
    h, w = cam.cam.height, cam.cam.width
    zbuf = np.asarray(
        world.client.getCameraImage(w, h, view, cam.cam.proj, renderer=p.ER_TINY_RENDERER)[3],
        dtype=np.float32,
    ).reshape(h, w)
    holed = zbuf.copy()
    holed[h // 2 - 5 : h // 2 + 5, 3 * w // 8 : 5 * w // 8] = np.nan  # inside the end wall ahead
    holed[3, :] = np.nan
    filled = fill_zbuf(holed)
    assert np.isfinite(filled).all()
    np.testing.assert_allclose(filled[h // 2 - 5 : h // 2 + 5], zbuf[h // 2 - 5 : h // 2 + 5],
                               rtol=0, atol=1e-6)  # fmt: skip
    assert (filled[3] == 1.0).all()
    assert fill_zbuf(zbuf) is zbuf  # nothing to fill: no copy

    # a render whose z-buffer has holes still gives finite depth everywhere
    real = world.client.getCameraImage

    def with_holes(*a, **k):
        out = list(real(*a, **k))
        z = np.asarray(out[3], dtype=np.float32).reshape(h, w)
        z[h // 2 - 5 : h // 2 + 5, 3 * w // 8 : 5 * w // 8] = np.nan
        out[3] = z.ravel()
        return tuple(out)

    world.client.getCameraImage = with_holes
    try:
        f = cam.read(world)
    finally:
        world.client.getCameraImage = real
    assert np.isfinite(f.depth_m).all()
    assert f.depth_m[h // 2, w // 2] == pytest.approx(BOX[1] - 5.0 - 0.22, abs=0.03)


def fire_scene(heat=True):
    layers = {}
    if heat:
        layers["heat_sources"] = [
            {"center": [7.0, 2.85], "size": [1.0, 0.12], "temperature": 75.0, "height": 0.8}
        ]
    w = World(make_map(corridor(**layers)))
    w.reset(seed=0)
    return w


def test_radiator_hot_in_thermal_not_flame_coloured_in_rgb():
    w = fire_scene()
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    w.place_robot(Pose2(7.0, 1.2, math.pi / 2))  # facing the radiator, 1.6 m away
    cam, th = RgbdCamera(CameraConfig(noise_std=0.0)), ThermalCamera(ThermalConfig(noise_std=0.0))
    for s in (cam, th):
        s.reset(w)
    f, t = cam.read(w), th.read(w)
    rad = f.segmentation == w.heat_bodies[0]
    assert rad.mean() > 0.05
    rgb = f.rgb[rad].astype(int)
    flame_like = (rgb[:, 0] > 180) & (rgb[:, 0] - rgb[:, 2] > 100)
    assert flame_like.mean() < 0.05, "a radiator is not flame-coloured"
    assert t.temperature_c.max() > 60.0
    # and a fire is both: flame-coloured and much hotter
    w.set_fires(np.array([[7.0, 2.3]]), np.array([0.3]), np.array([0.8]))
    f, t = cam.read(w), th.read(w)
    fire = f.segmentation == w.fire_bodies[0]
    rgb = f.rgb[fire].astype(int)
    assert fire.any() and ((rgb[:, 0] > 180) & (rgb[:, 0] - rgb[:, 2] > 100)).mean() > 0.9
    assert t.temperature_c.max() > 300.0
    w.close()


def test_smoke_lowers_rgb_contrast_much_more_than_thermal():
    w = fire_scene(heat=False)
    w.set_fires(np.array([[7.0, 1.5]]), np.array([0.3]), np.array([0.8]))
    w.place_robot(Pose2(4.0, 1.5, 0.0))
    cam, th = RgbdCamera(CameraConfig(noise_std=0.0)), ThermalCamera(ThermalConfig(noise_std=0.0))
    for s in (cam, th):
        s.reset(w)

    def contrasts():
        f, t = cam.read(w), th.read(w)
        fire = f.segmentation == w.fire_bodies[0]
        wall = np.isin(f.segmentation, w.wall_bodies)
        rgb = f.rgb.astype(np.float64)
        c_rgb = np.linalg.norm(rgb[fire].mean(0) - rgb[wall].mean(0))
        c_th = t.temperature_c.max() - np.median(t.temperature_c)
        return c_rgb, c_th

    clear = contrasts()
    w.smoke.density[:] = 1.0 * w.smoke.open  # dense smoke between robot and fire
    smoky = contrasts()
    rgb_kept, th_kept = smoky[0] / clear[0], smoky[1] / clear[1]
    assert rgb_kept < 0.25, f"RGB keeps {rgb_kept:.0%} of its contrast in smoke"
    assert th_kept > 0.6, f"thermal keeps {th_kept:.0%}"
    assert rgb_kept < 0.4 * th_kept
    w.close()


def test_thermal_camera_is_a_separate_lower_resolution_camera(world):
    cam, th = RgbdCamera(CameraConfig()), ThermalCamera(ThermalConfig())
    for s in (cam, th):
        s.reset(world)
    f, t = cam.read(world), th.read(world)
    assert t.temperature_c.size < f.depth_m.size
    offset = np.linalg.norm(t.extrinsics[:3, 3] - f.extrinsics[:3, 3])
    assert 0.01 <= offset <= 0.10, "mounted a few centimetres from the RGB camera"
    assert not np.allclose(t.intrinsics, f.intrinsics)


def test_thermal_view_reprojected_from_rgb_agrees_with_its_own_render():
    w = fire_scene()
    w.set_fires(np.array([[7.0, 2.0], [5.0, 1.0]]), np.array([0.3, 0.25]), np.array([0.8, 0.5]))
    cam = RgbdCamera(CameraConfig(noise_std=0.0))
    own = ThermalCamera(ThermalConfig(noise_std=0.0))
    rgb_view = ThermalCamera(ThermalConfig(noise_std=0.0, source="rgb"))
    for s in (cam, own, rgb_view):
        s.reset(w)
    for pose in (Pose2(7.0, 0.6, math.pi / 2), Pose2(2.5, 1.5, 0.0), Pose2(4.0, 2.0, -0.6)):
        w.place_robot(pose)
        f = cam.read(w)
        depth_a, seg_a, eye_a = own.view.see(w)
        depth_b, seg_b, eye_b = rgb_view.view.see(w, f)
        np.testing.assert_allclose(eye_a, eye_b)
        assert (seg_a == seg_b).mean() > 0.95
        same = seg_a == seg_b
        np.testing.assert_allclose(depth_a[same], depth_b[same], rtol=0.1, atol=0.05)
        a, b = own.read(w), rgb_view.read(w, f)
        assert abs(a.temperature_c.max() - b.temperature_c.max()) < 30.0
        assert np.median(np.abs(a.temperature_c - b.temperature_c)) < 0.5
    with pytest.raises(ValueError, match="needs the RGB frame"):
        rgb_view.read(w)
    w.close()


def test_thermal_view_from_rgb_needs_a_camera_beside_it(world):
    cam = RgbdCamera(CameraConfig())
    tilted = ThermalCamera(ThermalConfig(source="rgb", pitch_deg=-20.0))
    for s in (cam, tilted):
        s.reset(world)
    with pytest.raises(ConfigError, match="pitch"):
        tilted.read(world, cam.read(world))
    with pytest.raises(ConfigError, match="thermal.source"):
        ThermalCamera(ThermalConfig(source="lwir"))


def test_smoke_is_emitted_diffuses_and_stays_out_of_walls():
    w = World(make_map(corridor(smoke={"emission": 1.0, "drift": [0.2, 0.0]})))
    w.reset(seed=0)
    w.set_fires(np.array([[5.0, 1.5]]), np.array([0.3]), np.array([0.8]))
    w.place_robot(Pose2(1.0, 1.5, 0.0))
    for _ in range(40):
        w.step(Action.IDLE)
    d = w.smoke.density
    assert d.sum() > 1.0
    assert (d[w.smoke.open == 0] == 0).all()
    near, left, right = w.smoke.at(np.array([[5.0, 1.5], [3.5, 1.5], [6.5, 1.5]]))
    assert near > right > left > 0, "spreads from the fire and drifts with +x"
    w.close()


def test_wheel_odometry_drifts_but_is_exact_without_noise(world):
    quiet = WheelOdometry(OdometryConfig(0.0, 0.0, 0.0, 0.0))
    noisy = WheelOdometry(OdometryConfig(trans_noise=0.05, rot_noise=0.05, scale_bias_std=0.03))
    world.place_robot(Pose2(1.0, 1.5, 0.0))
    for s in (quiet, noisy):
        s.reset(world)
    start = world.truth().robot_pose
    for a in [Action.FORWARD] * 10 + [Action.TURN_LEFT] * 4 + [Action.FORWARD] * 3:
        world.step(a)
        q, n = quiet.read(world), noisy.read(world)
    true_rel = start.between(world.truth().robot_pose)
    np.testing.assert_allclose(q.pose.as_array(), true_rel.as_array(), atol=1e-9)
    err = np.hypot(n.pose.x - true_rel.x, n.pose.y - true_rel.y)
    assert 1e-4 < err < 0.5
    assert dataclasses.is_dataclass(n) and isinstance(n.delta, Pose2)
