"""The differential-drive robot: five actions to wheel velocities, moved with real collision checks.

The robot is a cylinder (``RobotConfig.radius``). Each control step its commanded velocities ramp
under acceleration limits, and the pose is integrated in sub-moves no longer than
``PhysicsConfig.max_substep_m``. After each sub-move PyBullet's collision detection runs; on a contact
with penetration the robot is put back at the last free pose (refined by bisection), stops, and the
step reports what it hit. It therefore never passes through a wall, door or cart.
"""

from __future__ import annotations

import math

import pybullet as p

from ..config import PhysicsConfig, RobotConfig
from ..geometry import Pose2, wrap_angle
from ..types import Action
from .bodies import yaw_quat

PENETRATION_TOL = 1e-3  # [m] contacts deeper than this count as a collision
BISECTIONS = 3


class Robot:
    """The robot's body and motion on one PyBullet client."""

    def __init__(self, client, cfg: RobotConfig, physics: PhysicsConfig):
        self.client, self.cfg, self.physics = client, cfg, physics
        col = client.createCollisionShape(p.GEOM_CYLINDER, radius=cfg.radius, height=cfg.height)
        vis = client.createVisualShape(
            p.GEOM_CYLINDER, radius=cfg.radius, length=cfg.height, rgbaColor=(0.2, 0.3, 0.8, 1)
        )
        # A dynamic body (mass > 0) so that Bullet reports its contacts with the static world; the
        # simulation is never stepped, so it moves only where this class puts it.
        self.body = client.createMultiBody(
            1.0, col, vis, basePosition=(0, 0, cfg.height / 2 + 0.01)
        )
        self.pose = Pose2()
        self.v = 0.0
        self.w = 0.0

    def place(self, pose: Pose2) -> None:
        self.pose, self.v, self.w = pose, 0.0, 0.0
        self._set(pose)

    def _set(self, pose: Pose2) -> None:
        self.client.resetBasePositionAndOrientation(
            self.body, (pose.x, pose.y, self.cfg.height / 2 + 0.01), yaw_quat(pose.yaw)
        )

    def command(self, action: int) -> tuple[float, float]:
        """Target (v [m/s], w [rad/s]) for an action."""
        a = Action(action)
        v = self.cfg.max_speed if a == Action.FORWARD else 0.0
        w = {Action.TURN_LEFT: self.cfg.turn_rate, Action.TURN_RIGHT: -self.cfg.turn_rate}.get(
            a, 0.0
        )
        return v, w

    def drive(self, action: int, dt: float) -> int | None:
        """Move for ``dt`` [s] under ``action``; return the body hit, or None."""
        v_cmd, w_cmd = self.command(action)
        c = self.cfg
        v0, w0 = self.v, self.w
        v1 = v0 + max(-c.max_accel * dt, min(c.max_accel * dt, v_cmd - v0))
        w1 = w0 + max(-c.max_yaw_accel * dt, min(c.max_yaw_accel * dt, w_cmd - w0))
        v_mean, w_mean = 0.5 * (v0 + v1), 0.5 * (w0 + w1)
        dist = abs(v_mean) * dt
        n = max(1, math.ceil(dist / self.physics.max_substep_m))
        self.v, self.w = v1, w1
        for _ in range(n):
            start = self.pose
            target = self._advance(start, v_mean, w_mean, dt / n)
            hit = self._contact(target)
            if hit is None:
                self.pose = target
                continue
            lo, hi = 0.0, 1.0  # fraction of the sub-move that is free / blocked
            for _ in range(BISECTIONS):
                mid = 0.5 * (lo + hi)
                if self._contact(self._advance(start, v_mean, w_mean, mid * dt / n)) is None:
                    lo = mid
                else:
                    hi = mid
            self.pose = self._advance(start, v_mean, w_mean, lo * dt / n)
            self._set(self.pose)
            self.v = 0.0
            return hit
        return None

    @staticmethod
    def _advance(pose: Pose2, v: float, w: float, dt: float) -> Pose2:
        """Exact unicycle integration over ``dt`` at constant (v, w)."""
        th = pose.yaw
        if abs(w) < 1e-9:
            return Pose2(pose.x + v * dt * math.cos(th), pose.y + v * dt * math.sin(th), th)
        th1 = th + w * dt
        r = v / w
        return Pose2(
            pose.x + r * (math.sin(th1) - math.sin(th)),
            pose.y - r * (math.cos(th1) - math.cos(th)),
            wrap_angle(th1),
        )

    def _contact(self, pose: Pose2) -> int | None:
        """Put the body at ``pose`` and return a body it penetrates, or None."""
        self._set(pose)
        self.client.performCollisionDetection()
        for pt in self.client.getContactPoints(bodyA=self.body):
            if pt[8] < -PENETRATION_TOL:
                return pt[2]
        return None

    def clear_of(self, body: int, margin: float) -> bool:
        """True if ``body`` (at its current pose) is more than ``margin`` [m] from the robot."""
        return not self.client.getClosestPoints(self.body, body, margin)
