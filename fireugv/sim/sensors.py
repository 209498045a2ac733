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
from ..errors import ConfigError
from ..geometry import Pose2
from ..types import CameraFrame, LidarScan, OdometryReading, ThermalFrame

__all__ = ["CameraFrame", "LidarScan", "OdometryReading", "ThermalFrame", "Lidar2D", "RgbdCamera",
           "ThermalCamera", "OwnRender", "RgbReprojection", "WheelOdometry", "fill_zbuf"]  # fmt: skip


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


def fill_zbuf(zbuf: np.ndarray) -> np.ndarray:
    """The z-buffer (H, W) with its non-finite pixels filled; finite pixels are returned as they are.

    PyBullet's TinyRenderer leaves NaN on a few faces at some poses (hundreds of pixels on one
    wall). Each hole is filled along its row by linear interpolation between the nearest finite
    pixels (the edge value past a row's last one). A z-buffer is affine in screen coordinates over
    a plane, so a hole inside one face comes back exact. A row with no finite pixel is left at the
    far plane (no return).
    """
    bad = ~np.isfinite(zbuf)
    if not bad.any():
        return zbuf
    out = zbuf.copy()
    cols = np.arange(zbuf.shape[1])
    for r in np.flatnonzero(bad.any(axis=1)):
        good = ~bad[r]
        out[r, bad[r]] = np.interp(cols[bad[r]], cols[good], zbuf[r, good]) if good.any() else 1.0
    return out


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

    def world_pose(self, world) -> np.ndarray:
        """(4, 4) ``T_world_camera`` now."""
        pose = world.robot.pose
        T_w = np.eye(4)
        T_w[:2, :2] = [
            [math.cos(pose.yaw), -math.sin(pose.yaw)],
            [math.sin(pose.yaw), math.cos(pose.yaw)],
        ]
        T_w[:2, 3] = (pose.x, pose.y)
        return T_w @ self.T_robot_cam

    def render(self, world, flags: int):
        T = self.world_pose(world)
        eye, fwd, up = T[:3, 3], T[:3, 2], -T[:3, 1]
        view = p.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
        _, _, rgba, zbuf, seg = world.client.getCameraImage(
            self.width, self.height, view, self.proj, renderer=p.ER_TINY_RENDERER, flags=flags,
            shadow=0,
        )  # fmt: skip
        zbuf = fill_zbuf(np.asarray(zbuf, dtype=np.float32).reshape(self.height, self.width))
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
        body = np.clip(seg + 1, 0, len(world.glow) - 1)
        glowing = (world.glow[:, 0] >= 0)[body]
        if glowing.any():  # flames emit light: no shading
            rgb[glowing] = world.glow[body[glowing]]
        k = world.cfg.smoke.extinction_rgb
        if k > 0 and world.smoke.density.any():
            smoke = self.cam.smoke_integral(world, eye, world.robot.pose.yaw, depth)
            if smoke.any():  # where it is 0 the veil below leaves the colour as it is
                tau = np.exp(-k * smoke)[..., None]
                rgb = rgb * tau + np.asarray(c.smoke_color, dtype=np.float32) * (1.0 - tau)
        if c.noise_std > 0:
            rgb = rgb + self.rng.normal(0.0, c.noise_std, rgb.shape).astype(np.float32)
        rgb = np.clip(rgb + 0.5, 0, 255).astype(np.uint8)
        return CameraFrame(rgb, depth, seg, self.cam.K, self.cam.T_robot_cam)


class ThermalCamera:
    """A long-wave infrared camera a few centimetres beside the RGB one, at lower resolution.

    Its image comes from a segmentation of the scene as it sees it: each body's temperature (walls
    at ambient, heat sources at theirs, fires by intensity), mixed with the smoke's own temperature
    by the (weak) LWIR transmittance along each ray, blurred by the optics and with sensor noise.
    The segmentation is its own render (``cfg.source = "render"``), or the RGB frame's reprojected
    into it (``"rgb"``: ``RgbReprojection``, one render per step instead of two; pass the frame).
    """

    def __init__(self, cfg: ThermalConfig):
        self.cfg = cfg
        mount = (cfg.mount_x, cfg.mount_y, cfg.mount_z)
        self.cam = _PinholeRender(
            cfg.width, cfg.height, cfg.fov_deg, 0.05, cfg.far, mount, cfg.pitch_deg
        )
        sources = {"render": OwnRender, "rgb": RgbReprojection}
        if cfg.source not in sources:
            raise ConfigError(
                f"thermal.source: expected one of {', '.join(sources)}, got {cfg.source!r}"
            )
        self.view = sources[cfg.source](self.cam)
        self.rng = np.random.default_rng(0)

    def reset(self, world) -> None:
        self.rng = world.rng("thermal")

    def read(self, world, rgb: CameraFrame | None = None) -> ThermalFrame:
        """One frame; ``rgb`` is the RGB camera's frame of this instant (needed by ``source="rgb"``)."""
        c = self.cfg
        depth, seg, eye = self.view.see(world, rgb)
        lut = world.temperature
        temp = lut[np.clip(seg + 1, 0, len(lut) - 1)]
        k = world.cfg.smoke.extinction_thermal
        if k > 0 and world.smoke.density.any():
            smoke = self.cam.smoke_integral(world, eye, world.robot.pose.yaw, depth)
            if smoke.any():
                tau = np.exp(-k * smoke)
                temp = temp * tau + np.float32(world.cfg.smoke.temperature) * (1.0 - tau)
        if c.blur_sigma > 0:
            temp = cv2.GaussianBlur(temp, (0, 0), c.blur_sigma)
        if c.noise_std > 0:
            temp = temp + self.rng.normal(0.0, c.noise_std, temp.shape).astype(np.float32)
        temp = np.clip(temp, -40.0, c.max_temperature).astype(np.float32)
        return ThermalFrame(temp, self.cam.K, self.cam.T_robot_cam)


class OwnRender:
    """The thermal camera's depth and segmentation from its own ``getCameraImage``."""

    def __init__(self, cam: _PinholeRender):
        self.cam = cam

    def see(self, world, rgb: CameraFrame | None = None):
        """(h, w) float32 depth [m], (h, w) int32 body ids and the camera's world position."""
        _, depth, seg, eye = self.cam.render(world, 0)
        return depth, seg, eye


class RgbReprojection:
    """The thermal camera's depth and segmentation from the RGB frame's, without a render.

    The two cameras share their orientation and sit side by side, the baseline ``b`` along the image
    x axis, so a point keeps its depth ``z`` in both, and a thermal pixel's ray meets the RGB image
    on the RGB row of its elevation, ``f b / z`` pixels right of where it would at infinity: a few
    fixed-point steps on ``z`` find that pixel. Nearest-pixel sampling moves silhouettes by up to
    half an RGB pixel (0.4 thermal pixel); background hidden from the RGB camera takes the
    occluder's label. Against its own render (``benchmarks/bench_env.py``: 400 views of fires and
    heat sources on maps/train; 200 on maps/test agree): 1.6 % of pixels on another body, 0.7 % at
    another temperature (the edges of hot objects), thermal read 0.8 -> 0.24 ms;
    ``bench_fusion.py --thermal-source rgb`` scores the fused detector as with the render.
    """

    STEPS = 3  # fixed-point steps: 5 gives the same pixels; 0 (no parallax) 2.5 % on another body

    def __init__(self, cam: _PinholeRender):
        self.cam = cam
        self._key = None

    def _setup(self, rgb: CameraFrame) -> None:
        T = np.linalg.inv(rgb.extrinsics) @ self.cam.T_robot_cam  # thermal pose in the RGB frame
        base = T[:3, 3]
        if not (
            np.allclose(T[:3, :3], np.eye(3), atol=1e-9) and np.allclose(base[1:], 0.0, atol=1e-9)
        ):
            raise ConfigError("thermal.source = rgb: the thermal camera must have the RGB camera's "
                              "pitch and sit beside it (offset along its x axis only)")  # fmt: skip
        K1, K2, (h1, w1) = rgb.intrinsics, self.cam.K, rgb.depth_m.shape
        a = (np.arange(self.cam.width) + 0.5 - K2[0, 2]) / K2[0, 0]
        b = (np.arange(self.cam.height) + 0.5 - K2[1, 2]) / K2[1, 1]
        x_far, y = K1[0, 0] * (a + base[0] / self.cam.far) + K1[0, 2], K1[1, 1] * b + K1[1, 2]
        if x_far[0] < 0 or x_far[-1] > w1 or y[0] < 0 or y[-1] > h1:
            raise ConfigError("thermal.source = rgb: the thermal view must lie inside the RGB view")
        self._rows = np.clip(np.floor(y), 0, h1 - 1).astype(np.intp)  # RGB row of each row
        self._x_inf = (K1[0, 0] * a + K1[0, 2])[None, :]  # [px] RGB column of the ray at infinity
        self._shift = K1[0, 0] * base[0]  # [px m] disparity times depth
        self._width = w1
        self._key = (rgb.intrinsics.tobytes(), rgb.extrinsics.tobytes(), rgb.depth_m.shape)

    def see(self, world, rgb: CameraFrame | None = None):
        """(h, w) float32 depth [m], (h, w) int32 body ids and the camera's world position."""
        if rgb is None:
            raise ValueError("thermal.source = rgb: read(world, rgb) needs the RGB frame")
        if self._key != (rgb.intrinsics.tobytes(), rgb.extrinsics.tobytes(), rgb.depth_m.shape):
            self._setup(rgb)
        depth, seg = rgb.depth_m[self._rows], rgb.segmentation[self._rows]  # (h, W) RGB rows
        rows = np.arange(len(self._rows))[:, None]
        col = np.clip(np.floor(self._x_inf), 0, self._width - 1).astype(np.intp)
        col = np.broadcast_to(col, (len(rows), col.shape[1]))  # at infinity, then refined
        for _ in range(self.STEPS):
            x = self._x_inf + self._shift / depth[rows, col]
            col = np.clip(np.floor(x), 0, self._width - 1).astype(np.intp)
        return depth[rows, col], seg[rows, col], self.cam.world_pose(world)[:3, 3]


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
