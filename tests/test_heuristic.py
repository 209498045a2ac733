"""The viewpoint searcher's parts on constructed beliefs: view gain, goal keeping, doors, spraying."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fireugv.agent.astar import distance_field, path_to
from fireugv.agent.heuristic import HeuristicPolicy, make_heuristic, parse_fields, preset
from fireugv.agent.viewpoints import Viewpoint, best_viewpoint, view_gain, visible_cells
from fireugv.config import HeuristicConfig, heuristic_preset
from fireugv.errors import ConfigError
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.types import Action, Belief

FOV = math.radians(80)


def room_behind_doorway():
    """A 10 x 10 m grid (0.1 m cells): a wall along x = 5 m with a 1 m doorway at y in [4.5, 5.5];
    the room beyond (x > 5) is the target."""
    spec = GridSpec(0.0, 0.0, 0.1, 100, 100)
    wall = np.zeros(spec.shape, bool)
    wall[:, 50] = True
    wall[45:55, 50] = False
    room = np.zeros(spec.shape, bool)
    room[5:95, 52:95] = True
    return spec, wall, room


def test_a_room_seen_only_through_its_doorway_scores_its_floor_as_gain():
    spec, wall, room = room_behind_doorway()
    at_door = np.array([[4.5, 5.0]])
    g = view_gain(wall, room, spec, at_door, 6.0, FOV)
    facing_in = g[0, 0]  # ray 0 points along +x, through the doorway
    assert facing_in > 2.0, "standing in the doorway looking in reveals metres of the room"
    assert g[0, 36] == 0.0, "looking the other way reveals nothing of it"
    seen = visible_cells(wall, spec, (4.5, 5.0), 0.0, 6.0, FOV)
    cols = seen % spec.width
    assert (cols > 50).any() and room.reshape(-1)[seen].sum() > 100


def test_a_view_blocked_by_a_wall_gains_nothing():
    spec, wall, room = room_behind_doorway()
    behind_wall = np.array([[4.7, 1.5]])  # facing the wall, far from the doorway
    g = view_gain(wall, room, spec, behind_wall, 6.0, math.radians(20))
    assert g[0, 0] == 0.0
    assert (
        view_gain(np.ones(spec.shape, bool), room, spec, np.array([[6.0, 5.0]]), 6.0, FOV).max()
        == 0.0
    )


def test_view_gain_is_the_target_area_in_the_wedge():
    spec = GridSpec(0.0, 0.0, 0.1, 200, 200)
    open_floor = np.zeros(spec.shape, bool)
    target = np.ones(spec.shape, bool)
    g = view_gain(open_floor, target, spec, np.array([[10.0, 10.0]]), 5.0, math.radians(90))
    wedge = 0.25 * math.pi * (5.0**2 - 0.5**2)  # a quarter annulus from MIN_RANGE to the range
    assert g.max() == pytest.approx(wedge, rel=0.1)


def test_best_viewpoint_trades_gain_against_time():
    gain = np.zeros((2, 72))
    gain[0, 0], gain[1, 0] = 4.0, 5.0
    near, far = (
        best_viewpoint(gain, np.array([1.0, 30.0]), np.zeros(2), 0.8, 1.2, 2.0, 0.5)[:2],
        None,
    )
    assert near == (0, 0), "a little less floor next door beats a little more 30 m away"
    assert best_viewpoint(np.zeros((2, 72)), np.ones(2), np.zeros(2), 0.8, 1.2, 2.0, 0.5) is None
    del far


def test_distance_field_paths_go_round_walls():
    cost = np.ones((7, 7))
    cost[1:6, 3] = np.inf
    dist, pred = distance_field(cost, (3, 0))
    path = path_to(pred, (3, 0), (3, 6))
    assert path[0] == (3, 0) and path[-1] == (3, 6)
    assert all(np.isfinite(cost[r, c]) for r, c in path)
    assert dist[3, 6] > 6.0
    cost[:, 3] = np.inf
    dist, pred = distance_field(cost, (3, 0))
    assert path_to(pred, (3, 0), (3, 6)) == [] and not np.isfinite(dist[3, 6])


def open_belief(searched_everywhere: bool = False, yaw: float = 0.0) -> Belief:
    spec = GridSpec(-5.0, -5.0, 0.1, 100, 100)
    occ = np.zeros(spec.shape, np.uint8)
    occ[[0, -1], :] = occ[:, [0, -1]] = 255
    searched = np.full(spec.shape, searched_everywhere)
    return Belief(occ, np.zeros(spec.shape, np.uint8), spec, Pose2(0.0, 0.0, yaw), searched)


def test_a_reached_and_faced_viewpoint_is_dropped_and_its_view_not_chosen_again():
    pol = HeuristicPolicy()
    b = open_belief()
    pol.act(None, b)  # builds the planning grid
    pol.goal = Viewpoint(0.0, 0.0, 0.0, 5.0, 1.0)  # where the robot stands, the way it faces
    pol.act(None, b)
    assert pol.goal is None or (pol.goal.x, pol.goal.y, pol.goal.heading) != (0.0, 0.0, 0.0)
    assert pol.looked is not None and pol.looked.any(), "the view it had is remembered"


def test_a_viewpoint_not_yet_faced_turns_the_robot_toward_it():
    pol = HeuristicPolicy()
    b = open_belief()
    pol.act(None, b)
    pol.goal = Viewpoint(0.0, 0.0, math.pi / 2, 5.0, 1.0)
    assert pol.act(None, b) == Action.TURN_LEFT


def corridor_with_door(closed: bool) -> Belief:
    """A 1.2 m wide corridor along x; a door across it at x = 1 m, closed or open."""
    spec = GridSpec(-5.0, -5.0, 0.1, 100, 100)
    occ = np.full(spec.shape, 128, np.uint8)
    occ[44:56, 20:90] = 0  # corridor floor, y in [-0.6, 0.6]
    occ[43, 20:90] = occ[56, 20:90] = 255
    if closed:
        occ[44:56, 60:61] = 255  # the door leaf at x = 1.0
    return Belief(occ, np.zeros(spec.shape, np.uint8), spec, Pose2(0.45, 0.0, 0.0),
                  np.ones(spec.shape, bool))  # fmt: skip


def test_a_closed_door_seen_open_before_is_waited_at_then_retried_after_its_timeout():
    cfg = HeuristicConfig(search="viewpoint", door_wait=5, door_retry=30)
    pol = HeuristicPolicy(cfg)
    for _ in range(8):  # the door stands open: its cells are seen free
        pol.act(None, corridor_with_door(False))
    closed = corridor_with_door(True)
    pol.t += 1
    pol._plan_grid(closed)  # act does this every step
    pol.path = [(2.0, 0.0), (3.0, 0.0)]  # on its way through the doorway
    actions = [pol._follow(closed) for _ in range(cfg.door_wait)]
    assert actions == [Action.IDLE] * cfg.door_wait, "it waits for the door"
    pol._plan_grid(closed)
    assert pol._front(closed) == "transient"
    pol.path = [(2.0, 0.0)]
    assert pol._follow(closed) == Action.TURN_LEFT and (pol.held_until > pol.t).any(), (
        "then gives up on it"
    )
    pol.t += 1
    g = pol._plan_grid(closed)
    (r, c), _ = g.cell((1.0, 0.0))
    assert g.blocked[r, c], "held closed: no plan goes through it"
    pol.t += cfg.door_retry + 1
    g = pol._plan_grid(closed)
    assert not g.blocked[r, c] and np.isfinite(g.cost[r, c]), "after its timeout it is tried again"


def test_a_wall_never_seen_free_is_no_door():
    pol = HeuristicPolicy()
    closed = corridor_with_door(True)
    pol._plan_grid(closed)
    assert pol._front(closed) == "obstacle"


def hot_belief(fire_xy, yaw: float) -> Belief:
    b = open_belief(True, yaw)
    heat = b.heat.copy()
    (r, c), _ = b.spec.world_to_cell(np.array(fire_xy))
    heat[r - 2 : r + 3, c - 2 : c + 3] = 220
    return Belief(b.occupancy, heat, b.spec, b.pose, b.searched)


def test_it_sprays_a_fire_in_reach_and_ahead_and_turns_to_one_beside_it():
    pol = HeuristicPolicy()
    assert pol.act(None, hot_belief((0.8, 0.0), 0.0)) == Action.SPRAY
    pol = HeuristicPolicy()
    assert pol.act(None, hot_belief((0.0, 0.8), 0.0)) == Action.TURN_LEFT
    pol = HeuristicPolicy()
    assert pol.act(None, hot_belief((4.0, 0.0), 0.0)) == Action.FORWARD, "a far fire: drive to it"


def test_spraying_gives_up_after_its_patience_and_forgets_that_fire():
    pol = HeuristicPolicy(HeuristicConfig(search="viewpoint", spray_patience=3))
    b = hot_belief((0.8, 0.0), 0.0)
    assert [pol.act(None, b) for _ in range(3)] == [Action.SPRAY] * 3
    assert pol.act(None, b) != Action.SPRAY and pol.put_out


def test_presets_and_factory():
    assert preset("default").search == "frontier" and preset("viewpoint").search == "viewpoint"
    assert type(make_heuristic()).__name__ == "FrontierBaseline"
    assert isinstance(make_heuristic(preset("viewpoint")), HeuristicPolicy)
    with pytest.raises(ConfigError, match="heuristic preset 'nope'"):
        heuristic_preset("nope")
    with pytest.raises(ValueError, match="heuristic.search"):
        make_heuristic(HeuristicConfig(search="spiral"))
    assert parse_fields("search=frontier,door_wait=3") == {"search": "frontier", "door_wait": 3}
