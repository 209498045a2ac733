"""Thermal-to-RGB registration from the known mounting.

Each RGB pixel is back-projected with its depth, moved into the thermal camera's frame by the
calibrated extrinsics and projected with the thermal intrinsics; the thermal image is resampled
there (``cv2.remap``). Where depth is missing the plane at infinity (the rotation-only
homography) is used. The result is a temperature per RGB pixel, so both cues can be fused per pixel.
"""

from __future__ import annotations

import cv2
import numpy as np


class ThermalRegistration:
    """Resample thermal images onto the RGB pixel grid.

    Parameters
    ----------
    K_rgb, K_thermal : (3, 3) pinhole intrinsics.
    T_robot_rgb, T_robot_thermal : (4, 4) camera poses on the robot (OpenCV camera axes).
    rgb_shape : (H, W) of the RGB image.
    """

    def __init__(self, K_rgb, T_robot_rgb, K_thermal, T_robot_thermal, rgb_shape):
        self.K_th = np.asarray(K_thermal, dtype=np.float64)
        T = np.linalg.inv(np.asarray(T_robot_thermal)) @ np.asarray(T_robot_rgb)
        self.R, self.t = T[:3, :3], T[:3, 3]
        h, w = rgb_shape
        K = np.asarray(K_rgb, dtype=np.float64)
        u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        self.rays = np.stack(
            [(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], axis=-1
        )

    @classmethod
    def from_frames(cls, rgb_frame, thermal_frame) -> ThermalRegistration:
        return cls(rgb_frame.intrinsics, rgb_frame.extrinsics, thermal_frame.intrinsics,
                   thermal_frame.extrinsics, rgb_frame.depth_m.shape)  # fmt: skip

    def maps(self, depth_m: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """(H, W) float32 thermal-image coordinates (x, y) of each RGB pixel."""
        if depth_m is None:
            pts = self.rays @ self.R.T  # plane at infinity: rotation only
        else:
            pts = (self.rays * depth_m[..., None]) @ self.R.T + self.t
        z = np.maximum(pts[..., 2], 1e-6)
        K = self.K_th
        mx = K[0, 0] * pts[..., 0] / z + K[0, 2] - 0.5
        my = K[1, 1] * pts[..., 1] / z + K[1, 2] - 0.5
        return mx.astype(np.float32), my.astype(np.float32)

    def register(
        self, temperature_c: np.ndarray, depth_m: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Thermal image on the RGB grid.

        Returns
        -------
        temperature : (H, W) float32 [degC] (nearest border value outside the thermal view).
        valid : (H, W) bool, True where the pixel falls inside the thermal image.
        """
        mx, my = self.maps(depth_m)
        h, w = temperature_c.shape
        valid = (mx >= -0.5) & (mx <= w - 0.5) & (my >= -0.5) & (my <= h - 0.5)
        reg = cv2.remap(
            temperature_c.astype(np.float32),
            mx,
            my,
            cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_REPLICATE,
        )
        return reg, valid
