"""Reward and episode end: pure functions of two ground-truth snapshots, returning named terms.

Defaults are the paper's: +1 for a step that reduces the distance to the nearest burning fire, +5
per fire extinguished, -0.1 per step, -1 per collision. ``explore`` adds a bonus per m^2 of the
building the robot's map sees for the first time (0 by default). ``shaping="geodesic"`` replaces the progress
term by potential-based shaping on path distances (Ng, Harada and Russell 1999), so walls do not
reward pressing against them toward a fire in the next room.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .config import RewardConfig
from .errors import ConfigError
from .types import NAV_REACH, GroundTruth


def nearest_fire_distance(truth: GroundTruth, distance: Callable | None = None) -> float:
    """[m] from the robot centre to the nearest burning fire's edge (``inf`` when none burns).

    ``distance(x, y, fx, fy)`` gives a path distance; the default is the straight line.
    """
    f = truth.fires
    if not f.burning.any():
        return float("inf")
    p = truth.robot_pose
    pos, rad = f.position[f.burning], f.radius[f.burning]
    if distance is None:
        d = np.hypot(pos[:, 0] - p.x, pos[:, 1] - p.y)
    else:
        d = np.array([distance(p.x, p.y, fx, fy) for fx, fy in pos])
    return float(np.min(d - rad))


def check_reward(cfg: RewardConfig) -> None:
    """Raise ``ConfigError`` naming a reward option that has no meaning."""
    for name, value, known in (("shaping", cfg.shaping, ("paper", "geodesic")),
                               ("explore_source", cfg.explore_source, ("lidar", "camera"))):  # fmt: skip
        if value not in known:
            raise ConfigError(f"env.reward.{name}: {value!r} is not one of {', '.join(known)}")


def reward(
    before: GroundTruth,
    after: GroundTruth,
    cfg: RewardConfig,
    distance: Callable | None = None,
    new_area: float = 0.0,
):
    """(total, terms) for the step from ``before`` to ``after``; terms are named for logging.

    ``new_area`` [m^2]: what the robot's map saw for the first time during the step (``explore``)."""
    d0 = nearest_fire_distance(before, distance)
    # progress is toward the fires that were burning before the step (one put out is not "farther")
    d1 = nearest_fire_distance(_burning_as(after, before), distance)
    if cfg.shaping == "geodesic":
        fin0, fin1 = np.isfinite(d0), np.isfinite(d1)
        progress = cfg.progress * (d0 - cfg.gamma * d1) if fin0 and fin1 else 0.0
    else:
        progress = cfg.progress if np.isfinite(d0) and d0 - d1 > cfg.progress_epsilon else 0.0
    terms = {
        "progress": float(progress),
        "extinguish": cfg.extinguish * after.extinguished,
        "step": cfg.step,
        "collision": cfg.collision * float(after.collided),
    }
    if cfg.explore:
        terms["explore"] = cfg.explore * float(new_area)
    return float(sum(terms.values())), terms


def _burning_as(after: GroundTruth, before: GroundTruth) -> GroundTruth:
    from dataclasses import replace

    return replace(after, fires=replace(after.fires, burning=before.fires.burning.copy()))


def episode_end(after: GroundTruth, max_steps: int) -> tuple[bool, bool]:
    """(terminated, truncated): every fire out ends the episode; the step limit truncates it."""
    terminated = not after.fires.burning.any()
    return terminated, (not terminated) and after.step >= max_steps


def reached_fire(truth: GroundTruth, robot_radius: float) -> bool:
    """Navigation success: the robot's edge within ``NAV_REACH`` of a burning fire's edge."""
    return nearest_fire_distance(truth) - robot_radius <= NAV_REACH
