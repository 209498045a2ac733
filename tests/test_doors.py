"""Door leaves from the camera (``fireugv.perception.doors``) and the frontier baseline's use of
them: a room whose door was shut whenever the LiDAR looked is searched through that door."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fireugv.agent.frontier_baseline import DOOR_STANDOFF, FrontierBaseline
from fireugv.config import CameraConfig, PerceptionConfig, heuristic_preset
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.perception.doors import DoorGrid, door_pixels
from fireugv.sim.sensors import RgbdCamera
from fireugv.types import Action, Belief

DOOR_RGB = (120, 77, 44)  # the simulator's leaf colour, shaded (hue 26 deg, saturation 0.63)
WALL_RGB, FLOOR_RGB = (150, 146, 138), (110, 105, 98)
FLAME_RGB = (255, 200, 40)


def test_door_pixels_are_the_leaf_colour_only():
    img = np.array([[DOOR_RGB, WALL_RGB, FLOOR_RGB, FLAME_RGB, (30, 28, 26)]], np.uint8)
    assert door_pixels(img, PerceptionConfig()).tolist() == [[True, False, False, False, False]]


def frame(door_cols=slice(32, 48)):
    """A 64 x 48 frame: wall everywhere, a door leaf in ``door_cols``, all 2 m deep."""
    cam = RgbdCamera(CameraConfig()).cam
    rgb = np.empty((48, 64, 3), np.uint8)
    rgb[:] = WALL_RGB
    rgb[:, door_cols] = DOOR_RGB
    return rgb, np.full((48, 64), 2.0, np.float32), cam.K, cam.T_robot_cam


@pytest.mark.parametrize("yaw", [0.0, math.pi / 2])
def test_a_leaf_seen_in_two_frames_is_mapped_where_it_stands(yaw):
    spec = GridSpec(-5.0, -5.0, 0.05, 200, 200)
    grid = DoorGrid(PerceptionConfig(), spec)
    rgb, depth, K, T = frame()
    pose = Pose2(0.0, 0.0, yaw)
    assert grid.update(rgb, depth, K, T, pose) == 0 and not grid.mask().any()  # one frame: not yet
    assert grid.update(rgb, depth, K, T, pose) > 0
    rows, cols = np.nonzero(grid.mask())
    xy = spec.cell_to_world(np.stack([rows, cols], 1))
    ahead = xy @ np.array([math.cos(yaw), math.sin(yaw)])
    side = xy @ np.array([-math.sin(yaw), math.cos(yaw)])
    assert 1.9 < ahead.min() and ahead.max() < 2.7, "2 m deep (the camera ahead of the centre)"
    assert -1.1 < side.min() < -0.5 and side.max() < 0.15, "the leaf's columns: right of centre"
    grid.reset()
    assert not grid.mask().any()


def test_no_door_cells_from_walls_flames_or_far_leaves():
    spec = GridSpec(-5.0, -5.0, 0.05, 200, 200)
    grid = DoorGrid(PerceptionConfig(), spec)
    rgb, depth, K, T = frame(slice(0, 0))  # no leaf
    rgb[:, 10:20] = FLAME_RGB
    for _ in range(3):
        grid.update(rgb, depth, K, T, Pose2())
    assert not grid.mask().any()
    rgb, depth, K, T = frame()
    depth[:] = PerceptionConfig().door_range + 1.0
    for _ in range(3):
        grid.update(rgb, depth, K, T, Pose2())
    assert not grid.mask().any()


def test_the_env_belief_carries_the_door_mask_only_with_door_mapping_on():
    import dataclasses

    from fireugv.config import EnvConfig
    from fireugv.env import FireUGVEnv

    cfg = EnvConfig(max_steps=5)
    env = FireUGVEnv(maps="maps/val/twin_halls_a.yaml", config=cfg)
    env.reset(seed=0)
    b = env.belief()
    assert b.passable is not None and b.passable.shape == b.occupancy.shape
    off = dataclasses.replace(cfg, perception=dataclasses.replace(cfg.perception, doors=False))
    env2 = FireUGVEnv(maps="maps/val/twin_halls_a.yaml", config=off)
    env2.reset(seed=0)
    assert env2.belief().passable is None
    env.close(), env2.close()


SPEC = GridSpec(-6.0, -6.0, 0.05, 240, 240)


def closed_room(door_open: bool = False):
    """A 4 x 3 m room mapped all round, searched everywhere; its east wall has a 1 m door at
    x = 2, y in [-0.5, 0.5] (shut unless ``door_open``) with unknown space behind; the door mask
    holds the leaf's cells."""
    occ = np.full(SPEC.shape, 128, np.uint8)
    xs, ys = SPEC.cell_centers()
    X, Y = np.meshgrid(xs, ys)
    room = (np.abs(X) < 2.0) & (np.abs(Y) < 1.5)
    wall = (np.abs(X) < 2.1) & (np.abs(Y) < 1.6) & ~room
    occ[room], occ[wall] = 0, 255
    leaf = (X > 2.0) & (X < 2.1) & (np.abs(Y) < 0.5)
    if door_open:
        occ[leaf] = 0
        occ[(X >= 2.1) & (X < 4.0) & (np.abs(Y) < 1.5)] = 0  # the room behind, seen through it
    return Belief(occ, np.zeros(SPEC.shape, np.uint8), SPEC, Pose2(-1.0, 0.0, 0.0), room.copy(),
                  leaf.copy())  # fmt: skip


def test_the_paper_baseline_sees_a_closed_room_the_door_aware_one_plans_through_its_door():
    b = closed_room()
    paper = FrontierBaseline(heuristic_preset("paper"))
    paper.act(None, b)
    assert not paper.path and paper.goal is None, "no frontier, no door: nowhere to go"
    pol = FrontierBaseline(heuristic_preset("default"))
    pol.act(None, b)
    assert pol.path, "a plan to the door"
    assert pol.goal is not None and 1.7 < pol.goal[0] < 2.2 and abs(pol.goal[1]) < 0.5


def test_it_waits_out_of_the_swing_gives_the_door_up_and_with_no_other_way_waits_again():
    b = closed_room()
    cfg = heuristic_preset("default")
    pol = FrontierBaseline(cfg)
    x = 2.0 - DOOR_STANDOFF + 0.3  # within the stand-off of the leaf, facing it, out of its swing
    at = Belief(b.occupancy, b.heat, b.spec, Pose2(x, 0.0, 0.0), b.searched, b.passable)
    acts = [pol.act(None, at) for _ in range(cfg.door_wait)]
    assert acts == [Action.IDLE] * cfg.door_wait, "waits for the door"
    assert pol.act(None, at) == Action.TURN_LEFT and (pol.held_until > pol.t).any(), "given up on"
    assert pol.act(None, at) == Action.IDLE, "shut in: nowhere else to go, so it waits again"
    assert not (pol.held_until > pol.t).any() and pol.path, "the hold dropped, the door planned"


def test_a_held_door_is_planned_through_again_after_door_retry():
    b = closed_room()
    cfg = heuristic_preset("default")
    pol = FrontierBaseline(cfg)
    k = pol._block(b)
    everywhere = np.ones((SPEC.shape[0] // k, SPEC.shape[1] // k), bool)  # blocked planning cells
    before = pol._door_cells(b, everywhere)
    pol._hold(b, np.argwhere(b.passable))
    held = pol._door_cells(b, everywhere)
    pol.t += cfg.door_retry + 1
    again = pol._door_cells(b, everywhere)
    assert before.any() and not held.any() and np.array_equal(again, before)


def test_it_backs_out_of_a_shut_leafs_swing_before_waiting():
    """0.5 m from the shut leaf (inside a hinge leaf's swing) it does not wait there: its path
    leads to floor RETREAT_TO from the leaf, and there it waits; just inside SWING_CLEAR it has
    that far to drive (more than the 0.25 m a path point counts as reached in), not a turn."""
    from fireugv.agent.frontier_baseline import RETREAT_TO, SWING_CLEAR

    b = closed_room()
    pol = FrontierBaseline(heuristic_preset("default"))
    at = Belief(b.occupancy, b.heat, b.spec, Pose2(1.5, 0.0, math.pi), b.searched, b.passable)
    assert pol.act(None, at) != Action.IDLE
    leaf = SPEC.cell_to_world(np.argwhere(b.passable))
    end = np.array(pol.path[-1])
    assert np.hypot(*(leaf - end).T).min() >= RETREAT_TO - 0.05, "the path ends out of the swing"
    there = Belief(b.occupancy, b.heat, b.spec, Pose2(float(end[0]), float(end[1]), 0.0),
                   b.searched, b.passable)  # fmt: skip
    assert FrontierBaseline(heuristic_preset("default")).act(None, there) in (Action.IDLE, Action.FORWARD)
    step = Belief(b.occupancy, b.heat, b.spec, Pose2(float(end[0]) + 0.2, float(end[1]), 0.0),
                  b.searched, b.passable)  # fmt: skip
    assert FrontierBaseline(heuristic_preset("default")).act(None, step) == Action.IDLE, (
        "a step on from there it waits, out of the swing"
    )
    x = 2.0 - SWING_CLEAR + 0.05  # the leaf is at x = 2.0-2.1 m
    edge = Belief(b.occupancy, b.heat, b.spec, Pose2(x, 0.0, 0.0), b.searched, b.passable)
    pol = FrontierBaseline(heuristic_preset("default"))
    assert pol.act(None, edge) != Action.IDLE
    assert pol.path and math.dist(pol.path[-1], (x, 0.0)) > 0.25, "somewhere to drive to"


def test_when_the_door_opens_it_drives_through():
    pol = FrontierBaseline(heuristic_preset("default"))
    shut = closed_room()
    at = Belief(shut.occupancy, shut.heat, shut.spec, Pose2(0.4, 0.0, 0.0), shut.searched, shut.passable)
    assert pol.act(None, at) == Action.IDLE
    opened = closed_room(door_open=True)
    at = Belief(opened.occupancy, opened.heat, opened.spec, Pose2(1.2, 0.0, 0.0), opened.searched,
                opened.passable)  # fmt: skip
    assert pol.act(None, at) == Action.FORWARD
    assert pol.goal is not None and pol.goal[0] > 2.0, "the frontier behind the door"


def test_a_door_leaf_it_spins_in_front_of_is_held_as_wall_a_wall_is_not():
    """In a door's swing the leaf waits for the robot and the robot turns in front of it: the leaf
    cells in its path are held as wall (the plan then leads out); a wall ahead, or the paper
    preset, holds nothing."""
    from fireugv.agent.frontier_baseline import SWING_SPINS

    b = closed_room()
    at = Belief(b.occupancy, b.heat, b.spec, Pose2(1.5, 0.0, 0.0), b.searched, b.passable)
    pol = FrontierBaseline(heuristic_preset("default"))
    pol.act(None, at)
    assert pol._hold_leaf_ahead(at)
    held = pol.held_until > pol.t
    xy = SPEC.cell_to_world(np.argwhere(held))
    assert len(xy) and (np.abs(xy[:, 0] - 2.05) < 0.3).all() and (np.abs(xy[:, 1]) < 0.6).all(), (
        "the leaf's cells in its path, grown a little"
    )
    wall = Belief(b.occupancy, b.heat, b.spec, Pose2(0.0, 1.0, math.pi / 2), b.searched, b.passable)
    assert not pol._hold_leaf_ahead(wall), "the north wall is no door"
    paper = FrontierBaseline(heuristic_preset("paper"))
    paper.act(None, at)
    assert not paper._hold_leaf_ahead(at)
    assert SWING_SPINS > 12, "more than the escape's half turn each way"


def test_a_fire_behind_a_shut_door_is_planned_through_it_not_round_through_unknown_space():
    """The room's west wall has a gap onto unknown space: the LiDAR map alone has a way round
    (unknown cells at a cost) to a fire behind the shut east door. ``fire_doors`` plans through the
    door, 1.5 m off; without it (``doors: fallback`` for the fire too) the plan leads out west."""
    b = closed_room()
    xs, ys = SPEC.cell_centers()
    X, Y = np.meshgrid(xs, ys)
    occ = b.occupancy.copy()
    occ[(X < -1.9) & (X > -2.2) & (np.abs(Y) < 0.6)] = 128  # the gap in the west wall
    heat = np.zeros(SPEC.shape, np.uint8)
    (r, c), _ = SPEC.world_to_cell(np.array([3.0, 0.0]))
    heat[r - 1 : r + 2, c - 1 : c + 2] = 255
    at = Belief(occ, heat, SPEC, Pose2(0.5, 0.0, 0.0), b.searched, b.passable)
    pol = FrontierBaseline(heuristic_preset("default"))
    pol.act(None, at)
    assert pol.goal_is_fire and pol.path and min(x for x, _ in pol.path) > 0.0, "east, through the door"
    old = FrontierBaseline(dataclasses.replace(heuristic_preset("default"), fire_doors=False))
    old.act(None, at)
    assert old.path and min(x for x, _ in old.path) < -1.9, "west, out through the gap"


def test_a_room_closed_by_a_leaf_seen_in_part_is_left_through_the_whole_leaf():
    """The closed room's shut door with only its top 0.2 m seen as leaf: the unseen rest and its
    inflation close the doorway, and even the plan through the seen cells has no way. The robot then
    grows the seen cells along the LiDAR's line of the leaf (``leaf_extent``) and plans through the
    door; with ``leaf_extent: 0`` it has no plan and turns in place. The grown leaf covers the
    doorway, not the walls beyond ``leaf_extent``."""
    from fireugv.agent.frontier_baseline import SEALED_STEPS, door_leaves

    b = closed_room()
    xs, ys = SPEC.cell_centers()
    X, Y = np.meshgrid(xs, ys)
    part = b.passable & (Y > 0.3)
    at = Belief(b.occupancy, b.heat, SPEC, Pose2(-1.0, 0.0, 0.0), b.searched, part)
    off = FrontierBaseline(dataclasses.replace(heuristic_preset("default"), leaf_extent=0.0))
    assert off.act(None, at) == Action.TURN_LEFT and not off.path
    pol = FrontierBaseline(heuristic_preset("default"))
    pol.act(None, at)
    assert pol.path and 1.7 < pol.goal[0] < 2.3, "a plan to the door"
    assert pol.sealed_until == pol.t + SEALED_STEPS
    grown = door_leaves(at, pol.cfg.occupied_u8, pol.cfg.leaf_extent)
    assert grown[b.passable].all(), "the whole leaf"
    assert not grown[(X < 1.9) | (Y < -0.7) | (Y > 1.55)].any(), "not the walls beyond 1 m from the seen part"
