"""Raw sensors: what a real robot would measure, made from the simulated world.

Each sensor is built from its own config, takes its random stream from the world at ``reset`` and
makes one measurement per ``read(world)``: one ``rayTestBatch`` per LiDAR scan, one render per
camera frame. Outputs are frozen values in the robot's or the sensor's own frame; nothing here
carries ground truth.

Camera frames follow OpenCV: x right, y down, z forward. ``extrinsics`` is ``T_robot_camera``.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import pybullet as p

from ..config import CameraConfig, LidarConfig, OdometryConfig, ThermalConfig
from ..geometry import Pose2
from ..types import CameraFrame, LidarScan, OdometryReading, ThermalFrame

__all__ = ["CameraFrame", "LidarScan", "OdometryReading", "ThermalFrame", "Lidar2D", "RgbdCamera",
           "ThermalCamera", "WheelOdometry"]  # fmt: skip


class Lidar2D:
    """A planar scanner: one ``rayTestBatch`` in the scan plane per read."""

    def __init__(self, cfg: LidarConfig):
        self.cfg = cfg
        full = cfg.fov >= 2 * math.pi - 1e-9
        self.angles = np.linspace(-cfg.fov / 2, cfg.fov / 2, cfg.beams, endpoint=not full).astype(
            np.float32
        )
        self._cos, self._sin = np.cos(self.angles), np.sin(self.angles)
        self.rng = np.random.default_rng(0)

    def reset(self, world) -> None:
        self.rng = world.rng("lidar")

    def read(self, world) -> LidarScan:
        c, pose = self.cfg, world.robot.pose
        cy, sy = math.cos(pose.yaw), math.sin(pose.yaw)
        dx = c.max_range * (cy * self._cos - sy * self._sin)
        dy = c.max_range * (sy * self._cos + cy * self._sin)
        n = len(self.angles)
        start = np.empty((n, 3))
        start[:] = (pose.x, pose.y, c.height)
        end = np.stack([pose.x + dx, pose.y + dy, np.full(n, c.height)], axis=1)
        hits = world.client.rayTestBatch(start, end, numThreads=c.threads)
        frac = np.array([h[2] if h[0] >= 0 else 1.0 for h in hits], dtype=np.float64)
        ranges = frac * c.max_range
        std = np.full(n, c.noise_std)
        if c.smoke_noise_std > 0:
            od = world.smoke.column_density(
                pose.x, pose.y, pose.yaw + self.angles, c.max_range, 0.25
            )
            idx = np.clip((ranges / 0.25).astype(int), 0, od.shape[1] - 1)
            std = std + c.smoke_noise_std * od[np.arange(n), idx]
        ranges = ranges + self.rng.normal(0.0, 1.0, n) * std
        ranges = np.where(frac >= 1.0, np.inf, ranges)
        drop = (self.rng.random(n) < c.dropout) | (ranges < c.min_range)
        ranges = np.where(drop, np.nan, ranges).astype(np.float32)
        return LidarScan(self.angles, ranges, c.max_range)


def _intrinsics(width: int, height: int, fov_deg: float) -> np.ndarray:
    f = (height / 2.0) / math.tan(math.radians(fov_deg) / 2.0)
    return np.array([[f, 0.0, width / 2.0], [0.0, f, height / 2.0], [0.0, 0.0, 1.0]])


def _extrinsics(x: float, y: float, z: float, pitch_deg: float) -> np.ndarray:
    """``T_robot_camera`` for a camera looking ahead (robot x) pitched by ``pitch_deg``."""
    th = math.radians(pitch_deg)
    fwd = np.array([math.cos(th), 0.0, math.sin(th)])
    right = np.array([0.0, -1.0, 0.0])
    down = np.cross(fwd, right)
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = right, down, fwd, (x, y, z)
    return t


class _PinholeRender:
    """Shared geometry of a camera on the robot: view/projection matrices and per-column bearings."""

    def __init__(self, width, height, fov_deg, near, far, mount, pitch_deg):
        self.width, self.height, self.near, self.far = width, height, near, far
        self.K = _intrinsics(width, height, fov_deg)
        self.T_robot_cam = _extrinsics(*mount, pitch_deg)
        self.proj = p.computeProjectionMatrixFOV(fov_deg, width / height, near, far)
        xn = (np.arange(width) + 0.5 - self.K[0, 2]) / self.K[0, 0]
        self.col_bearing = -np.arctan(xn)  # [rad] left of the optical axis
        self.col_stretch = np.sqrt(1.0 + xn**2).astype(
            np.float32
        )  # horizontal range per unit depth

    def render(self, world, flags: int):
        pose = world.robot.pose
        t = self.T_robot_cam
        T_w = np.eye(4)
        T_w[:2, :2] = [
            [math.cos(pose.yaw), -math.sin(pose.yaw)],
            [math.sin(pose.yaw), math.cos(pose.yaw)],
        ]
        T_w[:2, 3] = (pose.x, pose.y)
        T = T_w @ t
        eye, fwd, up = T[:3, 3], T[:3, 2], -T[:3, 1]
        view = p.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
        _, _, rgba, zbuf, seg = world.client.getCameraImage(
            self.width, self.height, view, self.proj, renderer=p.ER_TINY_RENDERER, flags=flags,
            shadow=0,
        )  # fmt: skip
        zbuf = np.asarray(zbuf, dtype=np.float32).reshape(self.height, self.width)
        depth = self.far * self.near / (self.far - (self.far - self.near) * zbuf)
        return (
            rgba,
            depth.astype(np.float32),
            np.asarray(seg, dtype=np.int32).reshape(self.height, self.width),
            eye,
        )

    def smoke_integral(self, world, eye, yaw: float, depth: np.ndarray) -> np.ndarray:
        """(H, W) [m] smoke density integrated along each pixel's (horizontal) ray up to its depth."""
        ds = world.smoke.grid.resolution / 2
        table = world.smoke.column_density(eye[0], eye[1], yaw + self.col_bearing, self.far, ds)
        dist = depth * self.col_stretch[None, :]
        idx = np.clip((dist / ds).astype(np.int64), 0, table.shape[1] - 1)
        return table[np.arange(self.width)[None, :], idx]


class RgbdCamera:
    """RGB, depth and segmentation from one ``getCameraImage``; smoke veils the colour."""

    def __init__(self, cfg: CameraConfig):
        self.cfg = cfg
        mount = (cfg.mount_x, cfg.mount_y, cfg.mount_z)
        self.cam = _PinholeRender(
            cfg.width, cfg.height, cfg.fov_deg, cfg.near, cfg.far, mount, cfg.pitch_deg
        )
        self.rng = np.random.default_rng(0)

    def reset(self, world) -> None:
        self.rng = world.rng("camera")

    def read(self, world) -> CameraFrame:
        c = self.cfg
        rgba, depth, seg, eye = self.cam.render(world, 0)
        rgb = (
            np.asarray(rgba, dtype=np.uint8)
            .reshape(c.height, c.width, 4)[..., :3]
            .astype(np.float32)
        )
        glow = world.glow[np.clip(seg + 1, 0, len(world.glow) - 1)]
        rgb = np.where(glow[..., :1] >= 0, glow, rgb)  # flames emit light: no shading
        k = world.cfg.smoke.extinction_rgb
        if k > 0 and world.smoke.density.any():
            tau = np.exp(-k * self.cam.smoke_integral(world, eye, world.robot.pose.yaw, depth))[
                ..., None
            ]
            rgb = rgb * tau + np.asarray(c.smoke_color, dtype=np.float32) * (1.0 - tau)
        if c.noise_std > 0:
            rgb = rgb + self.rng.normal(0.0, c.noise_std, rgb.shape).astype(np.float32)
        rgb = np.clip(rgb + 0.5, 0, 255).astype(np.uint8)
        return CameraFrame(rgb, depth, seg, self.cam.K, self.cam.T_robot_cam)


class ThermalCamera:
    """A long-wave infrared camera a few centimetres beside the RGB one, at lower resolution.

    Its image comes from its own segmentation render: each body's temperature (walls at ambient,
    heat sources at theirs, fires by intensity), mixed with the smoke's own temperature by the
    (weak) LWIR transmittance along each ray, blurred by the optics and with sensor noise.
    """

    def __init__(self, cfg: ThermalConfig):
        self.cfg = cfg
        mount = (cfg.mount_x, cfg.mount_y, cfg.mount_z)
        self.cam = _PinholeRender(
            cfg.width, cfg.height, cfg.fov_deg, 0.05, cfg.far, mount, cfg.pitch_deg
        )
        self.rng = np.random.default_rng(0)

    def reset(self, world) -> None:
        self.rng = world.rng("thermal")

    def read(self, world) -> ThermalFrame:
        c = self.cfg
        _, depth, seg, eye = self.cam.render(world, 0)
        lut = world.temperature
        temp = lut[np.clip(seg + 1, 0, len(lut) - 1)]
        k = world.cfg.smoke.extinction_thermal
        if k > 0 and world.smoke.density.any():
            tau = np.exp(-k * self.cam.smoke_integral(world, eye, world.robot.pose.yaw, depth))
            temp = temp * tau + np.float32(world.cfg.smoke.temperature) * (1.0 - tau)
        if c.blur_sigma > 0:
            temp = cv2.GaussianBlur(temp, (0, 0), c.blur_sigma)
        if c.noise_std > 0:
            temp = temp + self.rng.normal(0.0, c.noise_std, temp.shape).astype(np.float32)
        temp = np.clip(temp, -40.0, c.max_temperature).astype(np.float32)
        return ThermalFrame(temp, self.cam.K, self.cam.T_robot_cam)


class WheelOdometry:
    """Wheel odometry with drift: per-step noise proportional to motion and a per-episode scale bias."""

    def __init__(self, cfg: OdometryConfig):
        self.cfg = cfg
        self.rng = np.random.default_rng(0)
        self._last_true = Pose2()
        self.pose = Pose2()
        self._scale = 1.0

    def reset(self, world) -> None:
        self.rng = world.rng("odometry")
        self._scale = 1.0 + self.rng.normal(0.0, self.cfg.scale_bias_std)
        self._last_true = world.robot.pose
        self.pose = Pose2()

    def read(self, world) -> OdometryReading:
        c, true = self.cfg, world.robot.pose
        d = self._last_true.between(true)
        self._last_true = true
        trans = math.hypot(d.x, d.y)
        n = self.rng.normal(0.0, 1.0, 3)
        k = self._scale + c.trans_noise * n[0]
        dyaw = d.yaw * (1.0 + c.rot_noise * n[1]) + c.rot_per_trans_noise * trans * n[2]
        delta = Pose2(d.x * k, d.y * k, dyaw)
        self.pose = self.pose.compose(delta)
        dt = world.cfg.physics.control_dt
        return OdometryReading(delta, self.pose, math.copysign(trans * k, d.x) / dt, dyaw / dt)
