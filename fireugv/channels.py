"""The observation's coarse channels: the whole building around the robot, 0.5 m a pixel.

The local channels ("occupancy", "heat": ``fireugv.observation``) show 8 m around the robot. These
show 32 m (``ObservationConfig.coarse_cell`` x ``size``), so the network sees where the rest of the
building is, which floor the camera still has to search and where the robot has already been. Each
is one small class with one job; all are ``size x size`` uint8, heading-up, the robot at the
centre, drawn from the belief alone (``types.Belief``: the SLAM map, the heat grid, the camera's
searched mask, the pose estimate), never from ground truth.

The map-frame grids are pooled once per step to coarse cells (``CoarseMap``), then every channel is
cut from its pooled grid with the same heading-up crop as the local channels:

- "coarse_occupancy": each coarse cell's most obstacle-like reading (max-pooled, so a 0.1 m wall
  stays a wall; unknown 128 where nothing in it is known to be occupied);
- "coarse_heat": each coarse cell's hottest reading (max-pooled: a fire stays at full heat);
- "coarse_unsearched": the share of the cell's floor (not believed occupied) the camera has not
  looked at, 0-255;
- "cost_to_go": the path length over the believed-free floor (0.3 m blocks) to the nearest floor
  still to search (a frontier, or floor the camera never looked at: ``mapping.frontier``), 0 there
  rising to 254 at ``COST_RANGE``, 255 where no such floor is in reach: downhill is the way to
  search next;
- "trail": 255 where the robot is, fading linearly to 0 over ``trail_steps`` steps since it was last
  in a cell (the channel's memory, cleared by ``reset``).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from .config import ObservationConfig
from .errors import ConfigError
from .geometry import Pose2
from .grid import GridSpec
from .mapping.frontier import search_distance
from .types import Belief

UNKNOWN = 128  # occupancy value of never-seen cells (and of everything beyond the grid)
OCCUPIED_U8 = 170  # an occupancy reading at or above this is believed an obstacle
LOCAL = ("occupancy", "heat")  # drawn by fireugv.observation.ObservationBuilder itself
COST_RANGE = 32.0  # [m] the path length "cost_to_go" reads 254 at (the coarse window's side)
COST_CELL = 0.3  # [m] blocks of the cost-to-go wave: fine enough that a 0.9 m door stays open


def crop_matrix(spec: GridSpec, pose: Pose2, size: int, cell: float) -> np.ndarray:
    """(2, 3) affine map from crop pixel (col, row) to grid cell (col, row) coordinates, for a
    ``size x size`` heading-up crop of ``cell`` [m] pixels centred on ``pose``."""
    n, c, r = size, cell, spec.resolution
    cy, sy = math.cos(pose.yaw), math.sin(pose.yaw)
    # crop (col j, row i) -> robot (x, y) = (n/2 - i - 0.5, n/2 - j - 0.5) * c
    # robot -> world: X = px + cy x - sy y, Y = py + sy x + cy y; world -> cell: (X - ox)/r - 0.5
    a = np.array([[0.0, -c], [-c, 0.0]])  # d(x, y)/d(j, i)
    b = np.array([(n / 2 - 0.5) * c, (n / 2 - 0.5) * c])
    rot = np.array([[cy, -sy], [sy, cy]])
    lin = rot @ a / r
    off = (rot @ b + (pose.x - spec.origin_x, pose.y - spec.origin_y)) / r - 0.5
    return np.hstack([lin, off[:, None]]).astype(np.float64)


def crop(grid: np.ndarray, spec: GridSpec, pose: Pose2, size: int, cell: float, outside: int,
         nearest: bool = False) -> np.ndarray:  # fmt: skip
    """The heading-up ``size x size`` crop of ``grid`` (over ``spec``) around ``pose``; pixels
    beyond the grid read ``outside``."""
    flags = (cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR) | cv2.WARP_INVERSE_MAP
    return cv2.warpAffine(grid, crop_matrix(spec, pose, size, cell), (size, size), flags=flags,
                          borderMode=cv2.BORDER_CONSTANT, borderValue=outside)  # fmt: skip


class CoarseMap:
    """The map-frame belief pooled to ``coarse_cell`` cells, once per observation for every coarse
    channel.

    ``factor`` fine cells a side make a coarse cell (0.5 m / 0.1 m = 5); a map grid whose side is
    not a multiple of it is padded with unknown, cold, unsearched cells."""

    def __init__(self, cfg: ObservationConfig, fine: GridSpec):
        self.factor = max(1, round(cfg.coarse_cell / fine.resolution))
        if abs(self.factor * fine.resolution - cfg.coarse_cell) > 1e-6:
            raise ConfigError(
                f"env.observation.coarse_cell: {cfg.coarse_cell} m is not a whole number of the "
                f"map's {fine.resolution} m cells"
            )
        k = self.factor
        self.spec = GridSpec(fine.origin_x, fine.origin_y, fine.resolution * k,
                             -(-fine.width // k), -(-fine.height // k))  # fmt: skip
        self.fine = fine
        self._cache: dict[str, np.ndarray] = {}

    def at(self, belief: Belief) -> CoarseMap:
        """The pooled grids of ``belief``, each computed on first use and shared by the channels
        that draw from it (one ``at`` per observation)."""
        self._cache, self._belief = {}, belief
        return self

    def _fine(self, a: np.ndarray, fill) -> np.ndarray:
        """``a`` padded with ``fill`` to a whole number of coarse cells a side."""
        k, (h, w) = self.factor, self.spec.shape
        if a.shape == (h * k, w * k):
            return a
        pad = np.full((h * k, w * k), fill, a.dtype)
        pad[: a.shape[0], : a.shape[1]] = a
        return pad

    def _max_pool(self, a: np.ndarray, fill) -> np.ndarray:
        """Each coarse cell's largest fine reading (a centred k x k dilation read at the block
        centres: several times faster than a reshaped NumPy max)."""
        k = self.factor
        a = self._fine(a, fill)
        if k == 1:
            return a.copy()
        return np.ascontiguousarray(cv2.dilate(a, np.ones((k, k), np.uint8))[k // 2 :: k, k // 2 :: k])

    def occupancy(self) -> np.ndarray:
        """The most obstacle-like reading: an occupied cell wins, else unknown over free."""
        if "occupancy" not in self._cache:
            self._cache["occupancy"] = self._max_pool(self._belief.occupancy, UNKNOWN)
        return self._cache["occupancy"]

    def heat(self) -> np.ndarray:
        if "heat" not in self._cache:
            self._cache["heat"] = self._max_pool(self._belief.heat, 0)
        return self._cache["heat"]

    def unsearched(self) -> np.ndarray:
        """0-255: the share of each coarse cell's floor the camera has not looked at."""
        if "unsearched" not in self._cache:
            b = self._belief
            todo = cv2.compare(b.occupancy, OCCUPIED_U8, cv2.CMP_LT)  # 255: floor
            if b.searched is not None:
                todo = cv2.bitwise_and(todo, cv2.compare(b.searched.view(np.uint8), 0, cv2.CMP_EQ))
            todo = self._fine(todo, 0)
            h, w = self.spec.shape  # the block mean (exact for a whole-number scale)
            self._cache["unsearched"] = cv2.resize(todo, (w, h), interpolation=cv2.INTER_AREA)
        return self._cache["unsearched"]


    def cost_to_go(self) -> tuple[GridSpec, np.ndarray]:
        """(its grid, 0-255 image): path length to the nearest floor still to search."""
        if "cost" not in self._cache:
            b = self._belief
            spec, dist = search_distance(b.occupancy, b.searched, b.spec, COST_CELL, COST_RANGE)
            img = np.clip(np.rint(dist * (spec.resolution * 254.0 / COST_RANGE)), 0, 254)
            self._cache["cost"] = np.where(dist < 0, 255, img).astype(np.uint8)
            self._cache["cost_spec"] = spec
        return self._cache["cost_spec"], self._cache["cost"]


class CoarseOccupancy:
    name = "coarse_occupancy"

    def draw(self, m: CoarseMap, pose: Pose2, cfg: ObservationConfig) -> np.ndarray:
        return crop(m.occupancy(), m.spec, pose, cfg.size, cfg.coarse_cell, UNKNOWN, nearest=True)


class CoarseHeat:
    name = "coarse_heat"

    def draw(self, m: CoarseMap, pose: Pose2, cfg: ObservationConfig) -> np.ndarray:
        return crop(m.heat(), m.spec, pose, cfg.size, cfg.coarse_cell, 0, nearest=True)


class CoarseUnsearched:
    name = "coarse_unsearched"

    def draw(self, m: CoarseMap, pose: Pose2, cfg: ObservationConfig) -> np.ndarray:
        return crop(m.unsearched(), m.spec, pose, cfg.size, cfg.coarse_cell, 0, nearest=True)


class CostToGo:
    name = "cost_to_go"

    def draw(self, m: CoarseMap, pose: Pose2, cfg: ObservationConfig) -> np.ndarray:
        spec, img = m.cost_to_go()
        return crop(img, spec, pose, cfg.size, cfg.coarse_cell, 255, nearest=True)


class Trail:
    """Where the robot has been: the step it was last in each coarse cell, drawn as recency."""

    name = "trail"

    def __init__(self):
        self._last: np.ndarray | None = None  # (h, w) float32 step of the last visit, -inf never

    def reset(self) -> None:
        self._last = None

    def visit(self, m: CoarseMap, pose: Pose2, step: int) -> None:
        """Mark the coarse cell under the pose estimate as visited at ``step``."""
        if self._last is None or self._last.shape != m.spec.shape:
            self._last = np.full(m.spec.shape, -np.inf, np.float32)
        rc, inside = m.spec.world_to_cell(np.array([pose.x, pose.y]))
        if inside:
            self._last[rc[0], rc[1]] = step

    def draw(self, m: CoarseMap, pose: Pose2, cfg: ObservationConfig, step: int) -> np.ndarray:
        age = step - self._last
        img = np.clip(255.0 * (1.0 - age / cfg.trail_steps), 0.0, 255.0)
        img = np.where(np.isfinite(age), np.rint(img), 0.0).astype(np.uint8)
        return crop(img, m.spec, pose, cfg.size, cfg.coarse_cell, 0, nearest=True)


CHANNELS = {c.name: c for c in (CoarseOccupancy, CoarseHeat, CoarseUnsearched, CostToGo, Trail)}
"""the coarse channels by name (the local ones, ``LOCAL``, are the builder's own)"""


class CoarseChannels:
    """The configured coarse channels of one env, drawn from the belief each step (an unknown or
    repeated name is a ``ConfigError`` here, before any episode)."""

    def __init__(self, cfg: ObservationConfig):
        known = (*LOCAL, *CHANNELS)
        unknown = [c for c in cfg.channels if c not in known]
        if unknown or len(set(cfg.channels)) != len(cfg.channels) or not cfg.channels:
            raise ConfigError(
                f"env.observation.channels: {list(cfg.channels)}: expected distinct names among "
                f"{', '.join(known)}" + (f" ({unknown} unknown)" if unknown else "")
            )
        self.cfg = cfg
        self.channels = {n: CHANNELS[n]() for n in cfg.channels if n in CHANNELS}
        self.map: CoarseMap | None = None  # built for the first belief's grid
        self.trail = self.channels.get("trail")

    def reset(self) -> None:
        if self.trail is not None:
            self.trail.reset()

    def draw(self, belief: Belief, step: int) -> dict[str, np.ndarray]:
        """``{name: (size, size) uint8}`` for every configured coarse channel."""
        if not self.channels:
            return {}
        if self.map is None or self.map.fine != belief.spec:
            self.map = CoarseMap(self.cfg, belief.spec)
        m = self.map.at(belief)
        if self.trail is not None:
            self.trail.visit(m, belief.pose, step)
        out = {}
        for name, ch in self.channels.items():
            if ch is self.trail:
                out[name] = ch.draw(m, belief.pose, self.cfg, step)
            else:
                out[name] = ch.draw(m, belief.pose, self.cfg)
        return out
