"""Why an episode failed: every failed episode of any policy sorted into one stage of the task.

``EpisodeWitness`` watches an episode step by step (ground truth and the belief the policy decided
on) and keeps, per fire, the first step at which

1. its floor came into the camera's view (a belief cell within the fire's disc was ``searched``),
2. it was detected (heat at least ``DETECT_U8`` within ``DETECT_MARGIN`` of its disc),
3. it was reached (the robot's edge within ``NAV_REACH`` of the fire's edge: navigation success),

and whether it was put out. A failed episode (a fire still burning at the limit) is classified by
its least advanced burning fire, the one that failed it whatever the others did:

==========================  =================================================================
``never in view``           the camera never looked at the fire's floor (search)
``in view, not detected``   looked at, never in the heat belief (perception)
``detected, not reached``   in the heat belief, never reached: a closed door, a cart, a livelock,
                            the planner's front check (``detail``: ``stuck`` when the robot moved
                            less than ``STUCK_M`` over the last ``STUCK_STEPS`` steps)
``reached, not put out``    reached and never put out (spray timing, aim, water)
``out of time``             the fire's last stage came within ``LATE_STEPS`` of the limit, or it
                            was being sprayed at the end: the policy was still on its way
==========================  =================================================================
"""

from __future__ import annotations

import math

import numpy as np

from .geometry import Pose2
from .types import NAV_REACH, Belief, GroundTruth

NOT_IN_VIEW = "never in view"
NOT_DETECTED = "in view, not detected"
NOT_REACHED = "detected, not reached"
NOT_PUT_OUT = "reached, not put out"
OUT_OF_TIME = "out of time"
CATEGORIES = (NOT_IN_VIEW, NOT_DETECTED, NOT_REACHED, NOT_PUT_OUT, OUT_OF_TIME)

DETECT_U8 = 150
"""[0-255] heat from which a belief cell holds a fire (the heuristic policy's default threshold)"""
DETECT_MARGIN = 0.3
"""[m] a detection this far outside a fire's disc is that fire's (the heat grid sees its surface)"""
LATE_STEPS = 60
"""[steps] a stage first reached this close to the step limit counts as running out of time"""
STUCK_STEPS, STUCK_M = 80, 1.0
"""a robot that moved less than STUCK_M [m] over its last STUCK_STEPS steps was stuck"""


class EpisodeWitness:
    """Per-fire first steps of view, detection and reach; ``verdict`` classifies the episode."""

    def __init__(self, robot_radius: float):
        self.robot_radius = robot_radius
        self.viewed = self.detected = self.reached = None
        self.trail: list[tuple[float, float]] = []
        self.spray_steps: list[int] = []

    def update(self, truth: GroundTruth, belief: Belief, world_to_belief: Pose2) -> None:
        """Fold in one step: ``belief`` as the policy saw it, ``world_to_belief`` its frame's view of
        the world (``Pose2()`` for a world-frame belief)."""
        f, step = truth.fires, truth.step
        n = len(f.radius)
        if self.viewed is None:
            self.viewed, self.detected, self.reached = (np.full(n, -1) for _ in range(3))
        p = truth.robot_pose
        self.trail.append((p.x, p.y))
        if truth.spraying:
            self.spray_steps.append(step)
        edge = np.hypot(f.position[:, 0] - p.x, f.position[:, 1] - p.y) - f.radius
        self.reached[(self.reached < 0) & (edge - self.robot_radius <= NAV_REACH)] = step
        centres = world_to_belief.transform(f.position)
        for i in range(n):
            if self.viewed[i] < 0 and _any_near(belief.searched, belief, centres[i], f.radius[i]):
                self.viewed[i] = step
            if self.detected[i] < 0:  # thresholded round the fire only, not over the whole grid
                if _any_near(belief.heat, belief, centres[i], f.radius[i] + DETECT_MARGIN, DETECT_U8):
                    self.detected[i] = step
                    self.viewed[i] = step if self.viewed[i] < 0 else self.viewed[i]

    def verdict(self, truth: GroundTruth, max_steps: int) -> tuple[str | None, str | None]:
        """(category, detail) of the episode at its end; (None, None) when every fire is out."""
        burning = np.flatnonzero(truth.fires.burning)
        if not len(burning):
            return None, None
        stages = [self._stage(i) for i in burning]
        stage, i = min(zip(stages, burning))
        last = max(self.viewed[i], self.detected[i], self.reached[i])
        spraying_at_end = bool(self.spray_steps) and self.spray_steps[-1] >= truth.step - 5
        if stage >= 1 and (last >= max_steps - LATE_STEPS or (stage == 3 and spraying_at_end)):
            return OUT_OF_TIME, CATEGORIES[stage]
        detail = None
        if stage == 2:
            tail = self.trail[-STUCK_STEPS:]
            moved = max(math.dist(tail[0], q) for q in tail) if tail else 0.0
            detail = "stuck" if moved < STUCK_M else "moving"
        return CATEGORIES[stage], detail

    def first_steps(self) -> dict:
        """Per fire, the first step of view, detection and reach (-1 for never)."""
        return {"viewed": self.viewed.tolist(), "detected": self.detected.tolist(),
                "reached": self.reached.tolist()}  # fmt: skip

    def _stage(self, i: int) -> int:
        """0 never in view, 1 in view, 2 detected, 3 reached."""
        if self.reached[i] >= 0:
            return 3
        if self.detected[i] >= 0:
            return 2
        return 1 if self.viewed[i] >= 0 else 0


def _any_near(mask: np.ndarray | None, belief: Belief, centre: np.ndarray, radius: float,
              at_least=True) -> bool:  # fmt: skip
    """Whether ``mask`` (over ``belief.spec``) is set (at least ``at_least``) at any cell within
    ``radius`` of ``centre``."""
    if mask is None:
        return False
    spec = belief.spec
    n = int(math.ceil(radius / spec.resolution))
    (r, c), inside = spec.world_to_cell(centre)
    if not inside:
        return False
    r0, r1, c0, c1 = (
        max(r - n, 0),
        min(r + n + 1, spec.height),
        max(c - n, 0),
        min(c + n + 1, spec.width),
    )
    xs, ys = spec.cell_centers()
    disc = np.hypot(xs[None, c0:c1] - centre[0], ys[r0:r1, None] - centre[1]) <= max(
        radius, spec.resolution
    )
    return bool((mask[r0:r1, c0:c1][disc] >= at_least).any())


def counts(episodes: list[dict]) -> dict:
    """{category: number of episodes} over the failed ones (every category, 0s included)."""
    out = dict.fromkeys(CATEGORIES, 0)
    for e in episodes:
        if e.get("failure"):
            out[e["failure"]] += 1
    return out
