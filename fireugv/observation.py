"""The egocentric observation: heading-up crops of the occupancy and heat grids, plus velocities.

Crop pixel ``(row, col)`` of a ``size x size`` crop with cell ``c`` sits at robot-frame
``x = (size/2 - row - 0.5) c`` (ahead) and ``y = (size/2 - col - 0.5) c`` (left): the robot is at
the centre facing the top. Heat believed outside the window is drawn on the window's border along
its bearing, so the agent keeps a direction to remembered fires; optionally
(``border_search``) so is the way to the nearest floor still to search.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from .channels import UNKNOWN, CoarseChannels, crop_matrix
from .config import VECTOR_SIZES, ObservationConfig
from .errors import ConfigError
from .geometry import Pose2
from .grid import GridSpec
from .mapping.frontier import search_exit
from .types import Belief

HEAT_CROPS = ("linear", "max")


@dataclass(frozen=True, eq=False)
class Observation:
    """occupancy, heat : (size, size) uint8 heading-up crops; velocity : (2,) float32 [m/s, rad/s]."""

    occupancy: np.ndarray
    heat: np.ndarray
    velocity: np.ndarray

    def as_dict(self) -> dict[str, np.ndarray]:
        return {"occupancy": self.occupancy, "heat": self.heat, "velocity": self.velocity}


class ObservationBuilder:
    """Builds ``Observation``s from the belief grids and the estimated pose."""

    def __init__(self, cfg: ObservationConfig, unsearched_u8: int = 0, max_steps: int = 500):
        """``unsearched_u8``: the heat grid's value for floor never looked at, the heat of the
        ``border_search`` mark (which needs it above 0, i.e. a heat-grid prior above ``l_min``);
        ``max_steps``: the episode's length, for the "time_left" input."""
        if cfg.heat_crop not in HEAT_CROPS:
            raise ConfigError(
                f"env.observation.heat_crop: {cfg.heat_crop!r} is not one of {', '.join(HEAT_CROPS)}"
            )
        if cfg.border_search and not unsearched_u8:
            raise ConfigError(
                "env.observation.border_search: marks the way to unsearched floor with the heat "
                "grid's value for it, which is 0: set perception.l_prior above perception.l_min"
            )
        self.cfg, self.unsearched_u8 = cfg, int(unsearched_u8)
        self.vector_size = cfg.vector_size  # an unknown vector input fails here
        self.coarse = CoarseChannels(cfg)  # so does an unknown channel
        self.max_steps = max_steps
        n = cfg.size
        # border pixels and their bearings from the centre [rad], for remembered heat
        ring = np.zeros((n, n), dtype=bool)
        ring[0, :] = ring[-1, :] = ring[:, 0] = ring[:, -1] = True
        self._ring = np.argwhere(ring)
        fwd = n / 2 - self._ring[:, 0] - 0.5
        left = n / 2 - self._ring[:, 1] - 0.5
        self._ring_bearing = np.arctan2(left, fwd)

    def reset(self) -> None:
        """A new episode: the channels' memories (the trail) cleared."""
        self.coarse.reset()

    def observe(self, belief: Belief, velocity: tuple[float, float], step: int,
                prev_action: int | None) -> dict[str, np.ndarray]:  # fmt: skip
        """The observation dict the config names: each channel (size, size) uint8, each vector
        input (k,) float32, from the belief, the odometry's (v, w), the episode's step and the last
        action (None at the start)."""
        cfg, out = self.cfg, {}
        local = self.build(belief.occupancy, belief.heat, belief.spec, belief.pose, velocity,
                           belief.searched)  # fmt: skip
        coarse = self.coarse.draw(belief, step)
        for name in cfg.channels:
            out[name] = getattr(local, name) if name in ("occupancy", "heat") else coarse[name]
        for name in cfg.vector:
            if name == "velocity":
                out[name] = local.velocity
            elif name == "prev_action":
                v = np.zeros(VECTOR_SIZES[name], np.float32)
                if prev_action is not None:
                    v[int(prev_action)] = 1.0
                out[name] = v
            else:  # time_left
                left = max(0.0, (self.max_steps - step) / self.max_steps)
                out[name] = np.array([left], np.float32)
        return out

    def crop_matrix(self, spec: GridSpec, pose: Pose2) -> np.ndarray:
        """(2, 3) affine map from crop pixel (col, row) to grid cell (col, row) coordinates."""
        return crop_matrix(spec, pose, self.cfg.size, self.cfg.cell)

    def crop(
        self, grid: np.ndarray, spec: GridSpec, pose: Pose2, outside: int, nearest: bool = False
    ) -> np.ndarray:
        n = self.cfg.size
        flags = (cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR) | cv2.WARP_INVERSE_MAP
        return cv2.warpAffine(grid, self.crop_matrix(spec, pose), (n, n), flags=flags,
                              borderMode=cv2.BORDER_CONSTANT, borderValue=outside)  # fmt: skip

    def build(self, occupancy_u8: np.ndarray, heat_u8: np.ndarray, spec: GridSpec, pose: Pose2,
              velocity: tuple[float, float], searched: np.ndarray | None = None) -> Observation:  # fmt: skip
        """Observation from uint8 grids over ``spec`` (map frame), the estimated pose and (v, w);
        ``searched`` (bool, on ``spec``: cells the camera looked at) is needed for ``border_search``."""
        occ = self.crop(occupancy_u8, spec, pose, UNKNOWN)
        heat = self.crop(self._footprint_max(heat_u8, spec), spec, pose, 0)
        if self.cfg.border_heat:
            self._border(heat, heat_u8, spec, pose)
        if self.cfg.border_search:
            if searched is None:
                raise ValueError("border_search needs the heat grid's searched mask")
            self._border_search(heat, occupancy_u8, searched, spec, pose)
        return Observation(occ, heat, np.asarray(velocity, dtype=np.float32))

    def _border_search(self, crop: np.ndarray, occupancy_u8: np.ndarray, searched: np.ndarray,
                       spec: GridSpec, pose: Pose2) -> None:  # fmt: skip
        """Mark the border pixel where the way to the nearest floor still to search leaves the
        window, with the faint heat unsearched floor has in the crop. (Not the heat at the goal
        itself: most goals are frontier cells the camera has looked at, at 0.)"""
        half = self.cfg.size * self.cfg.cell / 2
        found = search_exit(occupancy_u8, searched, spec, pose, half)
        if found is None:
            return
        (ex, ey), _ = found
        fwd, left = Pose2(pose.x, pose.y, pose.yaw).inverse().transform(np.array([ex, ey]))
        r, c = self._ring_pixels(np.array([math.atan2(left, fwd)]))[0]
        crop[r, c] = max(crop[r, c], self.unsearched_u8)

    def _ring_pixels(self, bearing: np.ndarray) -> np.ndarray:
        """(N, 2) (row, col) of the border pixels nearest each bearing [rad] from the centre."""
        gap = np.abs((self._ring_bearing[None, :] - bearing[:, None] + np.pi) % (2 * np.pi) - np.pi)
        return self._ring[np.argmin(gap, axis=1)]

    def _footprint_max(self, heat_u8: np.ndarray, spec: GridSpec) -> np.ndarray:
        """``heat_u8`` itself ("linear"), or ("max") each cell's maximum over the cells within a
        crop pixel's half-diagonal ``h`` of it. Every point lies within ``h`` of some pixel centre
        at any heading, so a lone hot cell then shows at full heat in at least one crop pixel (the
        four cells bilinear sampling reads there all hold it) instead of averaged with cold ones."""
        if self.cfg.heat_crop == "linear":
            return heat_u8
        k = 2 * math.ceil(self.cfg.cell * math.sqrt(0.5) / spec.resolution) + 1
        return cv2.dilate(heat_u8, np.ones((k, k), np.uint8))

    def _border(self, crop: np.ndarray, heat_u8: np.ndarray, spec: GridSpec, pose: Pose2) -> None:
        """Draw heat believed outside the window on the border pixel along its bearing."""
        # cells >= the threshold (OpenCV's scans are several times faster than NumPy's here)
        _, hot = cv2.threshold(
            heat_u8, int(self.cfg.heat_threshold * 255) - 1, 255, cv2.THRESH_BINARY
        )
        if not cv2.countNonZero(hot):
            return
        rc = cv2.findNonZero(hot).reshape(-1, 2)[:, ::-1]  # (col, row) -> (row, col), row-major
        rel = Pose2(pose.x, pose.y, pose.yaw).inverse().transform(spec.cell_to_world(rc))
        half = self.cfg.size * self.cfg.cell / 2
        out = (np.abs(rel[:, 0]) > half) | (np.abs(rel[:, 1]) > half)
        if not out.any():
            return
        bearing = np.arctan2(rel[out, 1], rel[out, 0])
        value = heat_u8[rc[out, 0], rc[out, 1]]
        pix = self._ring_pixels(bearing)
        np.maximum.at(crop, (pix[:, 0], pix[:, 1]), value)
