"""Labelled ground-truth beliefs, for measuring the task's ceiling and isolating a policy's parts.

A heuristic policy decides on a ``Belief`` (occupancy, heat, searched floor, pose). These functions
build one from the simulator's ground truth instead of (or on top of) the robot's sensors, so the
same policy can be run with perfect knowledge of one part of the task:

- ``fires_belief(env)``: the robot's own SLAM belief with the true burning fires painted into its
  heat grid (search is solved; approach, doors, carts and spraying are what is left);
- ``oracle_belief(env)``: the true building (walls, door leaves and carts where they are now), the
  true burning fires and the true pose, in the world frame: the task's ceiling within the step limit.

They read ``env.unwrapped``'s world and truth, so they stand at the edge beside ``evaluate``: no
agent imports them, and every result that uses one is labelled with its belief source.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .geometry import Pose2
from .grid import GridSpec
from .types import Belief

SOURCES = ("sensors", "fires", "oracle")
"""what a policy's belief is made from: the robot's sensors, + the true fires, or ground truth"""

FIRE_PEAK_U8 = 255
"""heat at a painted fire's centre; it falls off linearly to ``FIRE_EDGE_U8`` at its edge"""
FIRE_EDGE_U8 = 200


def paint_fires(heat: np.ndarray, spec: GridSpec, centres: np.ndarray, radii: np.ndarray) -> None:
    """Draw fires into ``heat`` (uint8 over ``spec``, in place): a disc per fire, hottest at its
    centre, so the hottest cell of a fire is its centre. ``centres`` (n, 2) [m] in ``spec``'s frame."""
    res = spec.resolution
    for (x, y), r in zip(np.asarray(centres).reshape(-1, 2), np.asarray(radii).reshape(-1)):
        n = int(np.ceil(r / res)) + 1
        (row, col), inside = spec.world_to_cell(np.array([x, y]))
        if not inside:
            continue
        r0, r1 = max(row - n, 0), min(row + n + 1, spec.height)
        c0, c1 = max(col - n, 0), min(col + n + 1, spec.width)
        xs, ys = spec.cell_centers()
        d = np.hypot(xs[None, c0:c1] - x, ys[r0:r1, None] - y)
        inside_disc = d <= max(r, res)
        value = FIRE_PEAK_U8 - (FIRE_PEAK_U8 - FIRE_EDGE_U8) * np.clip(d / max(r, res), 0, 1)
        patch = heat[r0:r1, c0:c1]
        patch[inside_disc] = np.maximum(patch[inside_disc], value[inside_disc].astype(np.uint8))


def world_to_map(env) -> Pose2:
    """``T_map_world``: the SLAM map frame's view of the world frame, from the current estimate and
    the true pose (so a fire drawn in the map lands where the robot's own map has it)."""
    u = env.unwrapped
    return u.pose_estimate.compose(u.truth.robot_pose.inverse())


def fires_belief(env) -> Belief:
    """The robot's SLAM belief with the true burning fires painted into (a copy of) its heat grid."""
    u = env.unwrapped
    b = u.belief()
    f = u.truth.fires
    heat = b.heat.copy()
    paint_fires(
        heat, b.spec, world_to_map(env).transform(f.position[f.burning]), f.radius[f.burning]
    )
    return dataclasses.replace(b, heat=heat)


def oracle_belief(env) -> Belief:
    """Ground truth as a belief, in the world frame: the building as it is now (walls, heat
    sources, door leaves, carts, the fires' solid bases, as the LiDAR sees them), every cell known,
    the door leaves that move and the carts marked ``passable`` (it knows they clear); the true fires
    as heat; the true pose; every cell searched."""
    u = env.unwrapped
    w, truth = u.world, u.truth
    spec = w.spec.grid
    now = w.true_occupancy()
    occupancy = np.where(now, 255, 0).astype(np.uint8)
    f = truth.fires
    paint = np.zeros(spec.shape, np.uint8)
    paint_fires(paint, spec, f.position, f.radius)
    fire_discs = paint > 0
    passable = now & ~w.static_occupancy() & ~fire_discs  # door leaves that move, carts
    heat = np.zeros(spec.shape, np.uint8)
    paint_fires(heat, spec, f.position[f.burning], f.radius[f.burning])
    return Belief(occupancy, heat, spec, truth.robot_pose, np.ones(spec.shape, bool), passable)


def belief_of(source: str):
    """The function that makes a policy's belief from an env, by source name (``SOURCES``)."""
    if source == "sensors":
        return lambda env: env.unwrapped.belief()
    if source == "fires":
        return fires_belief
    if source == "oracle":
        return oracle_belief
    raise ValueError(f"belief source {source!r}: expected one of {', '.join(SOURCES)}")
