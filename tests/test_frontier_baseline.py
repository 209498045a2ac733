"""The paper's frontier baseline's parts on constructed beliefs."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from fireugv.agent.astar import astar
from fireugv.agent.frontier_baseline import FrontierBaseline
from fireugv.agent.heuristic import parse_fields
from fireugv.config import HeuristicConfig
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.types import Action, Belief


def test_astar_goes_round_a_wall_and_reports_unreachable():
    blocked = np.zeros((20, 20), bool)
    blocked[2:20, 10] = True  # a wall with a gap at the top rows 0-1
    unknown = np.zeros_like(blocked)
    goal = np.zeros_like(blocked)
    goal[15, 15] = True
    path = astar(blocked, unknown, (15, 5), goal, (15, 15))
    assert path[0] == (15, 5) and path[-1] == (15, 15)
    assert min(r for r, _ in path) <= 1, "through the gap"
    assert all(not blocked[r, c] for r, c in path)
    assert all(max(abs(a[0] - b[0]), abs(a[1] - b[1])) == 1 for a, b in zip(path, path[1:]))
    blocked[0:2, 10] = True
    assert astar(blocked, unknown, (15, 5), goal, (15, 15)) == []
    # without a target: Dijkstra to the nearest goal cell
    blocked[:] = False
    goal[:] = False
    goal[5, 5] = goal[18, 18] = True
    assert astar(blocked, unknown, (7, 7), goal)[-1] == (5, 5)


def test_astar_settles_an_unreachable_goal_without_searching_and_keeps_the_searchs_paths(
    monkeypatch,
):
    """The reachability check gives the search's own answer (its paths, its []) on random grids;
    a goal closed off in a 640 x 640 grid of unknown is refused before the search, which would
    expand every other cell of it."""
    import fireugv.agent.astar as astar_mod

    rng = np.random.default_rng(0)
    for t in range(200):
        n = int(rng.integers(5, 30))
        blocked = rng.random((n, n)) < rng.uniform(0.2, 0.6)
        unknown = rng.random((n, n)) < 0.3
        goal = rng.random((n, n)) < 0.02
        start = (int(rng.integers(n)), int(rng.integers(n)))  # sometimes on a blocked cell
        target = None if t % 2 else (int(rng.integers(n)), int(rng.integers(n)))
        assert astar(blocked, unknown, start, goal, target) == astar_mod._search(
            blocked, np.where(unknown, 2.0, 1.0), start, goal, target
        )
    blocked = np.zeros((640, 640), bool)
    blocked[300:340, 300:340] = True
    blocked[310:330, 310:330] = False  # a room with no way in
    goal = np.zeros_like(blocked)
    goal[320, 320] = True

    def no_search(*args):
        raise AssertionError("searched for an unreachable goal")

    monkeypatch.setattr(astar_mod, "_search", no_search)
    assert astar(blocked, np.ones_like(blocked), (10, 10), goal, (320, 320)) == []


SPEC = GridSpec(-10.0, -10.0, 0.1, 200, 200)


def belief(pose, fire=None, wall_ahead=False):
    occ = np.zeros(SPEC.shape, np.uint8)  # all known free
    occ[:2], occ[-2:], occ[:, :2], occ[:, -2:] = 255, 255, 255, 255
    heat = np.zeros(SPEC.shape, np.uint8)
    if fire is not None:
        (r, c), _ = SPEC.world_to_cell(np.array(fire))
        heat[r, c] = 255
    if wall_ahead:
        xs, _ = SPEC.cell_centers()
        occ[:, (xs > 0.55) & (xs < 0.7)] = 255
    return Belief(occ, heat, SPEC, pose)


def test_sprays_a_fire_in_reach_and_ahead_turns_to_one_beside():
    pol = FrontierBaseline()
    assert pol.act(None, belief(Pose2(0, 0, 0), fire=(0.6, 0.0))) == Action.SPRAY
    assert pol.act(None, belief(Pose2(0, 0, 0), fire=(0.0, 0.6))) == Action.TURN_LEFT
    assert pol.act(None, belief(Pose2(0, 0, 0), fire=(0.0, -0.6))) == Action.TURN_RIGHT


def test_takes_a_fire_for_out_after_its_spray_patience_and_goes_for_the_next():
    # heat that outlasts a fire (cells the camera cannot look at again) must not hold the robot
    b = belief(Pose2(0, 0, 0), fire=(0.6, 0.0))
    (r, c), _ = SPEC.world_to_cell(np.array((4.0, 0.0)))
    b.heat[r, c] = 200  # a second, cooler fire farther on
    pol = FrontierBaseline(HeuristicConfig(spray_patience=5))
    assert [pol.act(None, b) for _ in range(5)] == [Action.SPRAY] * 5
    assert pol.act(None, b) == Action.FORWARD, "the sprayed one is out: drive to the other"
    assert pol.put_out and math.dist(pol.put_out[0], (0.6, 0.0)) < 0.1
    pol.reset()
    assert pol.put_out == [], "a new episode forgets what was put out"
    never = FrontierBaseline(HeuristicConfig(spray_patience=0))
    assert {never.act(None, b) for _ in range(40)} == {Action.SPRAY}
    # a fire that moves on (another hottest cell beyond 0.3 m) starts its own count
    pol = FrontierBaseline(HeuristicConfig(spray_patience=5, spray_cone=math.radians(30)))
    first = belief(Pose2(0, 0, 0), fire=(0.55, -0.25))
    assert [pol.act(None, first) for _ in range(4)] == [Action.SPRAY] * 4
    other = belief(Pose2(0, 0, 0), fire=(0.55, 0.25))
    assert [pol.act(None, other) for _ in range(5)] == [Action.SPRAY] * 5


def test_aims_within_its_spray_cone_measures_reach_to_the_near_surface_and_picks_the_nearest_fire():
    """The default sprays a fire only within 15 deg (the mist's 30 deg from the nozzle, through the
    pose's heading error), measures reach to the blob's nearest hot cell (a fire's base keeps the
    robot off its middle), and goes for the nearest of two saturated fires; the paper preset
    sprays at 25 deg, drives on at a wide fire's edge, and takes the first saturated cell."""
    from fireugv.config import heuristic_preset
    from fireugv.oracle import paint_fires

    default, paper = heuristic_preset("default"), heuristic_preset("paper")
    side = belief(Pose2(0, 0, 0), fire=(0.6, 0.28))  # 25 deg left, in reach
    assert FrontierBaseline(default).act(None, side) == Action.TURN_LEFT
    assert FrontierBaseline(paper).act(None, side) == Action.SPRAY
    wide = belief(Pose2(0, 0, 0))
    paint_fires(wide.heat, SPEC, np.array([[0.95, 0.05]]), np.array([0.35]))  # middle hottest
    assert FrontierBaseline(default).act(None, wide) == Action.SPRAY, "near surface 0.65 m: in reach"
    assert FrontierBaseline(paper).act(None, wide) == Action.FORWARD, "middle 0.95 m: drives on"
    two = belief(Pose2(0, 0, 0))
    paint_fires(two.heat, SPEC, np.array([[3.0, -4.0], [3.0, 1.0]]), np.array([0.3, 0.3]))
    pol = FrontierBaseline(default)
    pol.act(None, two)
    assert math.dist(pol.goal, (3.0, 1.0)) < 0.2, "the nearer fire"
    pol = FrontierBaseline(paper)
    pol.act(None, two)
    assert math.dist(pol.goal, (3.0, -4.0)) < 0.2, "the first saturated cell (lowest row)"


def test_heads_for_a_far_fire_and_never_drives_into_a_wall_ahead():
    pol = FrontierBaseline()
    assert pol.act(None, belief(Pose2(0, 0, 0), fire=(5.0, 0.0))) == Action.FORWARD
    pol.reset()
    a = pol.act(None, belief(Pose2(0, 0, 0), fire=(5.0, 0.0), wall_ahead=True))
    assert a != Action.FORWARD
    pol.reset()
    assert pol.act(None, belief(Pose2(0, 0, math.pi), fire=(5.0, 0.0))) in (
        Action.TURN_LEFT,
        Action.TURN_RIGHT,
    )


def test_blocked_front_turns_one_way_not_back_and_forth():
    """At a wall's end the path bearing flips sides: the escape keeps one turn direction."""
    pol = FrontierBaseline()
    b = belief(Pose2(0, 0, 0), fire=(5.0, 0.3), wall_ahead=True)
    acts = [pol.act(None, b) for _ in range(6)]  # the pose does not change: always blocked
    turns = [a for a in acts if a in (Action.TURN_LEFT, Action.TURN_RIGHT)]
    assert len(turns) == 6 and len(set(turns)) == 1, acts


def test_pushing_without_moving_leaves_a_felt_obstacle():
    """Forward commands that do not move the robot: the spot ahead becomes an obstacle."""
    pol = FrontierBaseline()
    b = belief(Pose2(0, 0, 0), fire=(5.0, 0.0))
    assert pol.act(None, b) == Action.FORWARD
    for _ in range(3):
        pol.act(None, b)  # the pose stays: pushing against something the map misses
    assert pol.bumps, "no felt obstacle recorded"
    bx, by, _ = pol.bumps[0]
    assert 0.25 < bx < 0.5 and abs(by) < 1e-6
    assert pol._front_blocked(b)
    blocked, _, spec = pol.planning_grid(b)
    (r, c), _ = spec.world_to_cell(np.array([bx, by]))
    assert blocked[r, c]
    pol.t += pol.cfg.bump_memory + 1  # forgotten after a while (a cart moves on)
    pol.planning_grid(b)
    assert not pol.bumps


def test_exploration_keeps_its_frontier_until_it_is_mapped():
    """Two frontiers: once one is chosen it is kept while it is still a frontier (no zig-zag)."""
    occ = np.full(SPEC.shape, 128, np.uint8)  # unknown everywhere ...
    xs, ys = SPEC.cell_centers()
    free = (np.abs(ys)[:, None] < 0.6) & (np.abs(xs)[None, :] < 3.0)  # ... but a known corridor
    occ[free] = 0
    pol = FrontierBaseline()
    b = Belief(occ, np.zeros(SPEC.shape, np.uint8), SPEC, Pose2(0.0, 0.0, 0.0))
    pol.act(None, b)
    first = pol.goal
    assert first is not None
    blocked, unknown, spec = pol.planning_grid(b)
    frontier = (
        ~blocked
        & ~unknown
        & cv2.dilate(unknown.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    )
    kept = pol._committed_goal(b, frontier, spec)
    assert kept is not None  # still next to unknown space: kept
    assert math.dist(spec.cell_to_world(np.array(kept)), first) < 0.3
    occ[:] = np.where(occ == 128, 0, occ)  # everything mapped: the frontier is gone
    b2 = Belief(occ, b.heat, SPEC, b.pose)
    blocked, unknown, spec = pol.planning_grid(b2)
    assert pol._committed_goal(b2, np.zeros_like(blocked), spec) is None


def test_explores_floor_the_camera_has_not_looked_at_not_specks():
    """A room mapped all round (no LiDAR frontier): with ``Belief.searched`` the goal is the unsearched
    half of the room; a speck of unsearched floor, or the floor under the robot, is no goal."""
    occ = np.full(SPEC.shape, 255, np.uint8)
    xs, ys = SPEC.cell_centers()
    room = (np.abs(ys)[:, None] < 2.0) & (np.abs(xs)[None, :] < 4.0)
    occ[room] = 0
    heat = np.zeros(SPEC.shape, np.uint8)
    searched = room & (xs[None, :] < 1.0)  # the west part was looked at, the east part was not
    pose = Pose2(0.0, 0.0, math.pi)
    pol = FrontierBaseline()
    pol.act(None, Belief(occ, heat, SPEC, pose, searched.copy()))
    assert pol.goal is not None and pol.goal[0] > 1.0, "heads for the unsearched east part"
    pol = FrontierBaseline()
    pol.act(None, Belief(occ, heat, SPEC, pose))
    assert pol.goal is None
    speck = room.copy()
    speck[100, 130] = False  # one unsearched cell 3 m east, and the robot's own surroundings
    speck[(np.abs(ys)[:, None] < 0.5) & (np.abs(xs)[None, :] < 0.5)] = False
    pol = FrontierBaseline()
    pol.act(None, Belief(occ, heat, SPEC, pose, speck))
    assert pol.goal is None
    pol = FrontierBaseline(HeuristicConfig(search_unsearched=False))
    pol.act(None, Belief(occ, heat, SPEC, pose, searched))
    assert pol.goal is None, "search off: LiDAR frontiers only"


def test_aims_at_the_farthest_path_point_in_sight_not_round_a_corner():
    """A zig-zag path in the open: the aim point is far along it (no turn for each zig); round a
    wall's end: the aim stops at the last point the straight line reaches without clipping it."""
    pol = FrontierBaseline()
    b = belief(Pose2(0, 0, 0))
    pol._plan(b, None)  # only to set the planning grid the sight lines are checked on
    zigzag = [(0.1 * i, 0.1 * (i % 2)) for i in range(1, 40)]
    pol.path = list(zigzag)
    x, _ = pol._in_sight(b.pose)
    assert 1.6 <= x <= 1.8  # as far as ``sight`` allows: 2.5 m of zig-zag (0.14 m per 0.1 m)
    # a wall from y = -3 up to y = 0.5 at x = 1: the path goes up past its end and back down
    occ = b.occupancy.copy()
    xs, ys = SPEC.cell_centers()
    occ[np.ix_((ys > -3) & (ys < 0.5), (xs > 0.95) & (xs < 1.05))] = 255
    walled = Belief(occ, b.heat, SPEC, b.pose)
    pol._plan(walled, None)
    pol.path = [(0.5, 0.1 * i) for i in range(1, 10)] + [(0.5 + 0.1 * i, 0.9) for i in range(1, 15)]
    pol.path += [(2.0, 0.9 - 0.1 * i) for i in range(1, 10)]
    target = pol._in_sight(b.pose)
    assert target is not None and target[1] >= 0.8  # up by the wall, not through it
    blocked, spec = pol._sight_grid
    line = np.linspace([0.0, 0.0], target, 60)
    rc, _ = spec.world_to_cell(line)
    assert not blocked[rc[:, 0], rc[:, 1]][3:].any()
    assert pol.cfg.sight > 0 and FrontierBaseline(HeuristicConfig(sight=0.0)).cfg.sight == 0.0


def test_parse_fields_types_each_field_and_names_the_fields_on_a_bad_one():
    assert parse_fields("sight=0,spray_patience=12,commit=false") == {
        "sight": 0.0, "spray_patience": 12, "commit": False}  # fmt: skip
    assert parse_fields("") == {}
    for bad in ("nope=1", "sight"):
        with pytest.raises(
            ValueError, match="is not FIELD=VALUE of HeuristicConfig .*spray_patience"
        ):
            parse_fields(bad)


def test_clearance_keeps_the_path_to_the_middle_of_a_corridor():
    """A 1.2 m corridor, the robot and a fire 0.3 m off its middle: the plain plan runs straight
    along that line (0.3 m from the wall is outside the inflation); with ``clearance`` 0.6 m the
    cells near the wall cost more and the path keeps nearer the middle."""
    occ = np.full(SPEC.shape, 255, np.uint8)
    xs, ys = SPEC.cell_centers()
    X, Y = np.meshgrid(xs, ys)
    occ[(np.abs(Y) < 0.6) & (np.abs(X) < 2.8)] = 0
    heat = np.zeros(SPEC.shape, np.uint8)
    (r, c), _ = SPEC.world_to_cell(np.array([2.4, -0.3]))
    heat[r, c] = 255
    b = Belief(occ, heat, SPEC, Pose2(-2.4, -0.3, 0.0))
    off_middle = {}
    for clearance in (0.0, 0.6):
        pol = FrontierBaseline(HeuristicConfig(clearance=clearance))
        pol._plan(b, (2.4, -0.3))
        mid = np.array([p for p in pol.path if abs(p[0]) < 1.5])
        off_middle[clearance] = float(np.abs(mid[:, 1]).mean())
    assert off_middle[0.0] > 0.2 and off_middle[0.6] < 0.1, off_middle


def test_clear_lines_stop_at_a_wall_and_leave_out_the_targets_own_body():
    from fireugv.agent.viewpoints import clear_lines

    spec = GridSpec(0.0, 0.0, 0.1, 40, 40)
    occ = np.zeros(spec.shape, bool)
    occ[:, 20] = True  # a wall at x = 2.0-2.1 m
    occ[18:23, 14:17] = True  # something solid round the target itself (x 1.4-1.7, y 1.8-2.3)
    fire = (1.55, 2.05)
    pts = np.array([[0.5, 2.05], [1.0, 3.5], [2.5, 2.05], [3.0, 1.0], [1.55, 3.9], [5.0, 2.05]])
    seen = clear_lines(occ, spec, pts, fire, own=0.3)
    assert seen.tolist() == [True, True, False, False, True, False], "the wall blocks, nothing else"
    assert not clear_lines(occ, spec, pts[:2], fire, own=0.0).any(), "its own body blocks without own"
    long = clear_lines(np.zeros(spec.shape, bool) | (np.arange(40) == 5)[None, :], spec,
                       [(0.1, 0.1), (3.9, 3.9)], (3.9, 0.1), own=0.0)  # fmt: skip
    assert long.tolist() == [False, True], "a line longer than 3 m is sampled all the way"
    off = clear_lines(occ, spec, [(-3.0, 2.05)], (-1.0, 2.05), own=0.0)
    assert off.tolist() == [True], "off the grid nothing blocks"


def test_a_fire_across_a_wall_is_neither_sprayed_nor_driven_at_the_plan_goes_round():
    """A fire 1.1 m off behind a wall (in reach of the goal disc round it): the default plans to
    floor on the fire's side, round the wall's end; the paper preset sprays through the wall."""
    b = belief(Pose2(0, 0, 0), fire=(1.3, 0.0))
    xs, ys = SPEC.cell_centers()
    rows = np.flatnonzero(ys < 2.0)
    cols = np.flatnonzero((xs > 0.55) & (xs < 0.7))
    b.occupancy[np.ix_(rows, cols)] = 255  # a wall from the south edge to y = 2 m, 0.6 m ahead
    from fireugv.config import heuristic_preset

    pol = FrontierBaseline()
    a = pol.act(None, b)
    assert a != Action.SPRAY
    assert pol.goal_is_fire and len(pol.path) > 5, "a planned path, not the straight last stretch"
    end = pol.path[-1]
    assert end[0] > 0.7, "it ends on the fire's side of the wall"
    assert max(y for _, y in pol.path) > 2.0, "round the wall's end"
    # in reach of its near surface, the wall 0.3 m ahead: the default does not spray it
    from fireugv.oracle import paint_fires

    rows2 = np.flatnonzero(ys < 2.0)
    cols2 = np.flatnonzero((xs > 0.3) & (xs < 0.4))
    b2 = belief(Pose2(0, 0, 0))
    paint_fires(b2.heat, SPEC, np.array([[1.0, 0.0]]), np.array([0.35]))
    b2.occupancy[np.ix_(rows2, cols2)] = 255
    assert FrontierBaseline().act(None, b2) != Action.SPRAY
    b3 = belief(Pose2(0, 0, 0), fire=(0.6, 0.0))
    b3.occupancy[np.ix_(rows2, cols2)] = 255
    assert FrontierBaseline(heuristic_preset("paper")).act(None, b3) == Action.SPRAY, "the paper preset sprays the wall"


def jamb(pose):
    """Known-free floor with a wall block ahead and to the right of the robot's start (x 0.2-1.2 m,
    y -1.2-0.05 m: a door jamb) and a wall along its right (y below -0.35 m from x = -1.5 m)."""
    b = belief(pose)
    xs, ys = SPEC.cell_centers()
    X, Y = np.meshgrid(xs, ys)
    occ = b.occupancy.copy()
    occ[(X > 0.2) & (X < 1.2) & (Y > -1.2) & (Y < 0.05)] = 255
    occ[(X > -1.5) & (X < 1.2) & (Y > -1.2) & (Y < -0.35)] = 255
    return Belief(occ, b.heat, SPEC, pose)


def test_a_blocked_front_turns_to_the_clear_heading_nearest_the_target_not_to_its_side():
    """Facing the jamb with the target to the right, the headings to the right stay blocked for
    several turns while one to the left is clear: ``clear_heading`` turns left, toward the way out
    nearest the target; without it the robot turns right, round to the way it came."""
    from fireugv.agent.frontier_baseline import TURN_STEP

    b = jamb(Pose2(0.0, 0.05, 0.0))
    pol = FrontierBaseline()
    assert pol._front_blocked(b) and not pol._front_blocked(b, 3 * TURN_STEP)
    assert all(pol._front_blocked(b, -k * TURN_STEP) for k in range(1, 10))
    assert pol._escape_side(b, -0.3) == 1
    target = [(2.0, 0.05 - 2.0 * math.tan(0.3))] * 3  # 0.3 rad right (within aim_tol)
    pol.path, pol._sight_grid, pol._doors = list(target), None, None
    assert pol._follow(b.pose, b) == Action.TURN_LEFT and pol.escape == 1
    off = FrontierBaseline(HeuristicConfig(clear_heading=False))
    off.path, off._sight_grid, off._doors = list(target), None, None
    assert off._follow(b.pose, b) == Action.TURN_RIGHT and off.escape == -1


def test_it_drives_on_past_a_jamb_before_turning_toward_the_target():
    """Beside the jamb (on its right, 0.35 m off), the front clear and one turn right not: with the
    target 40 deg right it drives on; 40 deg left, or past ``CLEAR_AHEAD_BEARING``, it turns."""
    from fireugv.agent.frontier_baseline import CLEAR_AHEAD_BEARING

    b = jamb(Pose2(0.0, 0.35, 0.0))
    pol = FrontierBaseline()
    assert not pol._front_blocked(b) and pol._front_blocked(b, -0.3)
    assert pol._drive_on(b, math.radians(-40))
    assert not pol._drive_on(b, math.radians(40)), "turning left is clear: it turns"
    assert not pol._drive_on(b, -CLEAR_AHEAD_BEARING - 0.1), "too far round: it turns"
    pol.path, pol._sight_grid, pol._doors = [(1.5, 0.35 - 1.5 * math.tan(math.radians(40)))] * 3, None, None
    assert pol._follow(b.pose, b) == Action.FORWARD
    off = FrontierBaseline(HeuristicConfig(clear_heading=False))
    off.path, off._sight_grid, off._doors = list(pol.path), None, None
    assert off._follow(b.pose, b) == Action.TURN_RIGHT


def test_standing_inside_the_inflation_beside_a_jamb_it_still_has_a_path_out():
    """0.1 m from a wall (inside its 0.25 m inflation): ``exit_ring`` frees the raw-free cells
    within the inflation round the robot, so the plan leads away to the fire; with one ring of
    planning cells freed only, every way out crosses inflated cells and there is no plan."""
    b = belief(Pose2(0.0, 0.0, math.pi), fire=(-3.0, 0.0))
    xs, _ = SPEC.cell_centers()
    occ = b.occupancy.copy()
    occ[:, (xs > 0.1) & (xs < 0.2)] = 255
    at = Belief(occ, b.heat, SPEC, b.pose)
    pol = FrontierBaseline()
    pol.act(None, at)
    assert pol.goal_is_fire and pol.path and pol.path[-1][0] < -1.5
    old = FrontierBaseline(HeuristicConfig(exit_ring=False))
    old.act(None, at)
    assert not old.path


def test_a_scan_return_ahead_that_the_map_holds_free_stops_the_robot():
    """A cart moving off ahead: the latest scan has its rear face 0.5 m ahead, the map still holds
    those cells free. ``scan_front`` keeps the robot from driving into it (and turns toward a clear
    heading); without it the robot drives on. A return off the swept path, or behind, stops
    nothing; a scan seen from a heading turned away is clear of it."""
    import dataclasses

    from fireugv.config import heuristic_preset

    free = belief(Pose2(1.0, 2.0, 0.5), fire=(1.0 + 5 * math.cos(0.5), 2.0 + 5 * math.sin(0.5)))
    cart = np.array([[0.5, y] for y in np.linspace(-0.3, 0.3, 7)])  # robot frame: ahead, across
    at = dataclasses.replace(free, scan=cart)
    pol = FrontierBaseline()
    assert pol.scan_ahead(at) and pol.act(None, at) != Action.FORWARD
    assert not pol.scan_ahead(at, yaw=0.5 + math.pi / 2), "turned a quarter: clear"
    assert FrontierBaseline(heuristic_preset("fallback")).act(None, at) == Action.FORWARD
    aside = dataclasses.replace(free, scan=np.array([[0.5, 0.6], [-0.5, 0.0], [1.5, 0.0]]))
    assert FrontierBaseline().act(None, aside) == Action.FORWARD, "beside, behind, beyond the check"


def test_the_env_belief_carries_the_latest_scan_in_the_robot_frame(tmp_path):
    import yaml
    from conftest import corridor

    from fireugv.env import FireUGVEnv

    path = tmp_path / "corridor.yaml"
    path.write_text(yaml.safe_dump(corridor()))
    env = FireUGVEnv(maps=str(path))
    env.reset(seed=0)
    env.step(int(Action.IDLE))
    b = env.belief()
    assert b.scan is not None and np.array_equal(b.scan, env.last_scan.points())
    r = np.hypot(b.scan[:, 0], b.scan[:, 1])
    assert len(r) > 100 and r.max() < 10.0, "the corridor's walls round the robot"
    env.close()


def test_a_moving_things_wake_in_the_unknown_band_is_no_frontier():
    """A corridor with unknown space at both ends: 1 m ahead a cart's wake (cells the LiDAR has
    seen whose log-odds pass through the unknown band), 2.5 m behind space no beam has reached.
    With ``Belief.seen`` the goal is the space never seen; without it (or ``frontier_seen`` off)
    the nearer wake is."""
    occ = np.full(SPEC.shape, 255, np.uint8)
    xs, ys = SPEC.cell_centers()
    corridor = (np.abs(ys)[:, None] < 0.6) & (np.abs(xs)[None, :] < 6.0)
    occ[corridor] = 0
    wake = corridor & (xs[None, :] > 1.0) & (xs[None, :] < 1.5)
    occ[wake] = 128
    never = corridor & (xs[None, :] < -2.5)
    occ[never] = 128
    seen = ~never
    pose = Pose2(0.0, 0.0, 0.0)
    heat = np.zeros(SPEC.shape, np.uint8)
    pol = FrontierBaseline()
    pol.act(None, Belief(occ, heat, SPEC, pose, seen=seen))
    assert pol.goal is not None and pol.goal[0] < -2.0, "to the space never seen"
    for other, b in ((FrontierBaseline(), Belief(occ, heat, SPEC, pose)),
                     (FrontierBaseline(HeuristicConfig(frontier_seen=False)), Belief(occ, heat, SPEC, pose, seen=seen))):  # fmt: skip
        other.act(None, b)
        assert other.goal is not None and 0.5 < other.goal[0] < 1.6, "the wake is the nearer frontier"


def test_the_env_belief_carries_the_lidar_seen_mask():
    import gymnasium as gym

    import fireugv  # noqa: F401

    env = gym.make("FireUGV-v0", maps="maps/val")
    env.reset(seed=0)
    env.step(int(Action.IDLE))
    b = env.unwrapped.belief()
    seen = env.unwrapped.occupancy.seen
    assert b.seen is seen and seen.any() and not seen.all()
    assert (b.occupancy[~seen] == 128).all(), "never seen is unknown"
    env.close()
