"""Reward and episode end: pure functions of two ground-truth snapshots, returning named terms.

Defaults are the paper's: +1 for a step that reduces the distance to the nearest burning fire, +5
per fire extinguished, -0.1 per step, -1 per collision. ``explore`` adds a bonus per m^2 of the
building the robot's map sees for the first time (0 by default).

The progress term is a class per ``reward.shaping`` value (``make_shaping``): ``paper``
(``StepProgress``, the paper's +progress for getting closer in a straight line) or ``geodesic``
(``GeodesicProgress``, potential-based shaping on path distances, Ng, Harada and Russell 1999, so
walls do not reward pressing against them toward a fire in the next room).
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


class StepProgress:
    """``paper``: ``progress`` for a step that brings the robot more than ``progress_epsilon``
    closer to the nearest burning fire's edge, else 0. The env measures in a straight line."""

    path_distance = False  # the env's distance: the straight line

    def __init__(self, cfg: RewardConfig):
        self.bonus, self.epsilon = cfg.progress, cfg.progress_epsilon

    def __call__(self, d_before: float, d_after: float) -> float:
        """The progress term for distances [m] before and after the step (``inf``: no fire)."""
        return self.bonus if np.isfinite(d_before) and d_before - d_after > self.epsilon else 0.0


class GeodesicProgress:
    """``geodesic``: potential-based shaping, ``progress * (d_before - gamma * d_after)`` on path
    distances round the static building (Ng, Harada and Russell 1999: the optimal policy is
    unchanged); 0 where either distance is infinite."""

    path_distance = True  # the env's distance: path lengths (``fireugv.geodesic``)

    def __init__(self, cfg: RewardConfig):
        self.scale, self.gamma = cfg.progress, cfg.gamma

    def __call__(self, d_before: float, d_after: float) -> float:
        """The progress term for distances [m] before and after the step (``inf``: no fire)."""
        if np.isfinite(d_before) and np.isfinite(d_after):
            return self.scale * (d_before - self.gamma * d_after)
        return 0.0


SHAPINGS = {"paper": StepProgress, "geodesic": GeodesicProgress}


def make_shaping(cfg: RewardConfig) -> StepProgress | GeodesicProgress:
    """The progress term of ``cfg.shaping``; ``ConfigError`` naming the field for another value."""
    if cfg.shaping not in SHAPINGS:
        raise ConfigError(
            f"env.reward.shaping: {cfg.shaping!r} is not one of {', '.join(SHAPINGS)}"
        )
    return SHAPINGS[cfg.shaping](cfg)


def check_reward(cfg: RewardConfig) -> None:
    """Raise ``ConfigError`` naming a reward option that has no meaning."""
    make_shaping(cfg)
    known = ("lidar", "camera")
    if cfg.explore_source not in known:
        raise ConfigError(
            f"env.reward.explore_source: {cfg.explore_source!r} is not one of {', '.join(known)}"
        )


def reward(
    before: GroundTruth,
    after: GroundTruth,
    cfg: RewardConfig,
    distance: Callable | None = None,
    new_area: float = 0.0,
    shaping: StepProgress | GeodesicProgress | None = None,
):
    """(total, terms) for the step from ``before`` to ``after``; terms are named for logging.

    ``distance`` : the path distance ``nearest_fire_distance`` takes (None: the straight line).
    ``new_area`` [m^2]: what the robot's map saw for the first time during the step (``explore``).
    ``shaping`` : the progress term, ``make_shaping(cfg)`` (built here when not given)."""
    shaping = make_shaping(cfg) if shaping is None else shaping
    d0 = nearest_fire_distance(before, distance)
    # progress is toward the fires that were burning before the step (one put out is not "farther")
    d1 = nearest_fire_distance(_burning_as(after, before), distance)
    progress = shaping(d0, d1)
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
