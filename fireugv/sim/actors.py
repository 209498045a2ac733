"""Moving things of the building: doors on schedules (or random) and carts on loops.

Both yield to the robot: a door does not close onto it and a cart waits rather than run into it, so
every contact is the robot's own doing (and counts as its collision).
"""

from __future__ import annotations

import math

import numpy as np

from ..config import CartConfig, DoorConfig
from .bodies import static_box, yaw_quat
from .mapfile import CartSpec, DoorSpec

CART_GAP = 0.5  # [m] a cart keeps at least this much free loop between itself and the cart ahead


class Door:
    """A door leaf. ``open_frac`` 0 is closed (leaf across the gap), 1 fully open
    (``DoorSpec.leaf_pose`` has the geometry)."""

    def __init__(self, client, spec: DoorSpec, cfg: DoorConfig):
        self.client, self.spec, self.cfg = client, spec, cfg
        self.mode = spec.mode if cfg.behaviour == "map" else cfg.behaviour
        half = (spec.width / 2, cfg.thickness / 2, cfg.height / 2)
        self.body = static_box(
            client, half, (spec.cx, spec.cy, cfg.height / 2), spec.yaw, (0.55, 0.35, 0.2, 1)
        )
        self.open_frac = 0.0
        self.target = 0.0

    def reset(self, rng: np.random.Generator) -> None:
        if self.mode == "random":
            self.target = float(rng.random() < 0.5)
        else:
            self.target = self._scheduled(0.0)
        self.open_frac = self.target
        self._place(self.open_frac)

    def _scheduled(self, t: float) -> float:
        s = self.spec
        if self.mode == "open":
            return 1.0
        if self.mode == "closed":
            return 0.0
        return float(((t + s.phase) % s.period) < s.open_time)

    def update(self, t: float, dt: float, rng: np.random.Generator, robot) -> None:
        """Advance to time ``t`` [s]; hold still where moving would touch the robot."""
        if self.mode == "random":
            if rng.random() < 1.0 - math.exp(-self.spec.toggle_rate * dt):
                self.target = 1.0 - self.target
        else:
            self.target = self._scheduled(t)
        if self.open_frac == self.target:
            return
        step = dt / self.cfg.move_time
        new = (
            min(self.target, self.open_frac + step)
            if self.target > self.open_frac
            else max(self.target, self.open_frac - step)
        )
        self._place(new)
        if robot.clear_of(self.body, 0.01):
            self.open_frac = new
        else:
            self._place(self.open_frac)

    def leaf_pose(self, frac: float) -> tuple[float, float, float]:
        """(x, y, yaw) of the leaf centre at open fraction ``frac``."""
        return self.spec.leaf_pose(frac)

    def _place(self, frac: float) -> None:
        x, y, yaw = self.leaf_pose(frac)
        self.client.resetBasePositionAndOrientation(
            self.body, (x, y, self.cfg.height / 2), yaw_quat(yaw)
        )


class Cart:
    """A cart driving round its closed loop of waypoints at constant speed; waits for the robot."""

    def __init__(self, client, spec: CartSpec, cfg: CartConfig):
        self.client, self.spec, self.cfg = client, spec, cfg
        pts = np.asarray(spec.path + (spec.path[0],), dtype=np.float64)
        seg = np.diff(pts, axis=0)
        self._pts, self._seg = pts, seg
        self._len = np.hypot(seg[:, 0], seg[:, 1])
        self._cum = np.concatenate([[0.0], np.cumsum(self._len)])
        half = (spec.length / 2, spec.width / 2, cfg.height / 2)
        self.body = static_box(
            client, half, (pts[0, 0], pts[0, 1], cfg.height / 2), 0.0, (0.3, 0.6, 0.3, 1)
        )
        self.s = 0.0
        self.blocked = False

    @property
    def loop_length(self) -> float:
        return float(self._cum[-1])

    def pose_at(self, s: float) -> tuple[float, float, float]:
        """(x, y, yaw) at arc length ``s`` [m] along the loop."""
        s = s % self.loop_length
        i = min(int(np.searchsorted(self._cum, s, side="right")) - 1, len(self._len) - 1)
        f = (s - self._cum[i]) / max(self._len[i], 1e-12)
        x, y = self._pts[i] + f * self._seg[i]
        return (float(x), float(y), math.atan2(self._seg[i, 1], self._seg[i, 0]))

    def _place(self, s: float) -> None:
        x, y, yaw = self.pose_at(s)
        self.client.resetBasePositionAndOrientation(
            self.body, (x, y, self.cfg.height / 2), yaw_quat(yaw)
        )

    ahead: Cart | None = None
    """the next cart on the same loop (``CartConfig.per_loop`` > 1), which this one keeps behind"""

    def reset(self, rng: np.random.Generator, robot, at: float | None = None) -> None:
        """Start at a random point of the loop that is clear of the robot, or at arc length ``at``."""
        if at is not None:
            self.s = at % self.loop_length
            self._place(self.s)
        else:
            for _ in range(32):
                self.s = float(rng.random() * self.loop_length)
                self._place(self.s)
                if robot.clear_of(self.body, self.cfg.clearance + 0.5):
                    break
        self.blocked = False

    def _too_close_behind(self, s: float) -> bool:
        """Arc length ``s`` leaves less than a cart's length and a gap to the cart ahead."""
        if self.ahead is None:
            return False
        gap = (self.ahead.s - s) % self.loop_length
        return gap < self.spec.length + CART_GAP

    def update(self, dt: float, robot) -> None:
        speed = self.spec.speed * self.cfg.speed_scale
        if speed <= 0:
            return
        new = (self.s + speed * dt) % self.loop_length
        if self._too_close_behind(new):
            self.blocked = True
            return
        self._place(new)
        self.blocked = not robot.clear_of(self.body, self.cfg.clearance)
        if self.blocked:
            self._place(self.s)
        else:
            self.s = new
