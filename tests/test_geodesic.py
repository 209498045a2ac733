"""Geodesic progress shaping: path distances around walls, the potential form, and the env wiring."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from conftest import ROOT, corridor, make_map
from scipy.spatial import ConvexHull

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.config import EnvConfig, RewardConfig, override
from fireugv.geodesic import GeodesicDistance
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.reward import nearest_fire_distance, reward
from fireugv.types import Action, FireTruth, GroundTruth

ROBOT_RADIUS = 0.25
FIRE, FIRE_RADIUS = (7.0, 1.0), 0.3
TIP = (5.0, 4.5)  # the free end of the wall between the robot's side and the fire's


def walled_room() -> dict:
    """A 10 m x 6 m room split at x = 5 by a wall from the floor to y = 4.5 (a 1.5 m gap above)."""
    return corridor(
        walls=[
            {"from": [0, 0], "to": [10, 0]}, {"from": [10, 0], "to": [10, 6]},
            {"from": [10, 6], "to": [0, 6]}, {"from": [0, 6], "to": [0, 0]},
            {"from": [5, 0], "to": [5, 4.5]},
        ],
        spawn_zones=[{"center": [3.0, 1.0], "size": [1.0, 1.0]}],
        fire_zones=[{"center": list(FIRE), "size": [1.0, 1.0]}],
    )  # fmt: skip


@pytest.fixture(scope="module")
def geo() -> GeodesicDistance:
    spec = make_map(walled_room())
    g = GeodesicDistance(spec.occupancy, spec.grid, ROBOT_RADIUS)
    g.reset(np.array([FIRE]))
    return g


def truth_at(x: float, y: float) -> GroundTruth:
    fires = FireTruth(np.array([FIRE]), np.array([FIRE_RADIUS]), np.array([0.5]), np.array([True]))
    return GroundTruth(
        step=0, time_s=0.0, robot_pose=Pose2(x, y, 0.0), robot_velocity=(0.0, 0.0),
        collided=False, collision_with=None, fires=fires, extinguished=0, spraying=False,
        water_used=0.0, water_left=200.0, doors_open=np.zeros(0), cart_poses=np.zeros((0, 3)),
    )  # fmt: skip


def around_tip(x: float, y: float) -> float:
    """[m] the taut string from (x, y) over the wall's end to the fire's centre: the wall (0.15 m
    thick, its end squared off 0.075 m past the tip) grown by the robot radius is a rounded box, and
    the string is the convex hull of the two points and the box's top less the segment between them."""
    corners = [(TIP[0] - 0.075, TIP[1] + 0.075), (TIP[0] + 0.075, TIP[1] + 0.075)]
    arc = np.linspace(0.0, math.pi, 181)
    top = [c + ROBOT_RADIUS * np.stack([np.cos(arc), np.sin(arc)], axis=1) for c in corners]
    hull = ConvexHull(np.vstack([[(x, y), FIRE], *top]))
    return hull.area - math.hypot(x - FIRE[0], y - FIRE[1])  # a 2D hull's "area" is its perimeter


def test_the_way_round_a_wall_is_the_detour(geo):
    for x, y in [(3.0, 1.0), (4.0, 1.0), (1.0, 2.0), (4.5, 0.5)]:
        d, taut = geo.distance(x, y, *FIRE), around_tip(x, y)
        assert d > math.hypot(x - FIRE[0], y - FIRE[1]) + 2.0
        # never shorter than the taut string (less the half cell the grid hugs walls by), at most
        # the 16-connected metric's 2.7 % and a cell longer
        assert taut - 0.05 <= d <= 1.027 * taut + 0.1


def test_in_the_open_it_is_the_straight_line(geo):
    for x, y in [(8.5, 1.0), (9.0, 4.0), (6.0, 5.0)]:  # the fire's side of the wall
        straight = math.hypot(x - FIRE[0], y - FIRE[1])
        assert geo.distance(x, y, *FIRE) == pytest.approx(straight, rel=0.03, abs=0.02)


def test_a_robot_touching_the_wall_snaps_to_free_space(geo):
    # 0.1 m from the wall face: inside the robot-radius band, still a finite, continuous distance
    inside, outside = geo.distance(4.82, 1.0, *FIRE), geo.distance(4.6, 1.0, *FIRE)
    assert math.isfinite(inside) and abs(inside - outside) < 0.3


def test_lookups_are_continuous_along_a_line(geo):
    d = [geo.distance(x, 2.5, *FIRE) for x in np.arange(0.5, 4.5, 0.02)]
    assert np.max(np.abs(np.diff(d))) < 0.04  # steps of 0.02 m; one cell is 0.1 m


def test_unreachable_fire_falls_back_to_the_straight_line():
    grid = GridSpec(0.0, 0.0, 0.05, 120, 80)  # 6 m x 4 m
    occ = np.zeros(grid.shape, bool)
    occ[:, 58:62] = True  # a full-height wall at x = 3 m seals the fire off
    g = GeodesicDistance(occ, grid, ROBOT_RADIUS)
    g.reset(np.array([[4.5, 2.0]]))
    assert g.distance(1.0, 2.0, 4.5, 2.0) == pytest.approx(3.5)
    # a fire not given to reset gets its field on first use
    assert g.distance(1.0, 2.0, 1.0, 3.5) == pytest.approx(1.5, rel=0.03)


def test_a_step_toward_the_fire_into_the_wall_is_no_progress(geo):
    cfg = RewardConfig()
    geodesic = override(cfg, {"shaping": "geodesic"})
    before = truth_at(4.0, 1.0)
    into_wall = truth_at(4.0 + 0.3 * 0.602, 1.0 - 0.3 * 0.799)  # nearer in a line, farther round
    assert nearest_fire_distance(into_wall) < nearest_fire_distance(before)
    _, paper = reward(before, into_wall, cfg)
    _, shaped = reward(before, into_wall, geodesic, geo.distance)
    assert paper["progress"] == 1.0
    assert shaped["progress"] <= 0.0
    # along the way round: positive, and about the way gained
    up = truth_at(4.0 + 0.3 * 0.275, 1.0 + 0.3 * 0.962)
    _, shaped = reward(before, up, geodesic, geo.distance)
    assert shaped["progress"] == pytest.approx(0.3, abs=0.12)


def test_shaping_is_potential_based(geo):
    cfg = override(RewardConfig(), {"shaping": "geodesic"})
    rng = np.random.default_rng(0)
    xy = np.array([3.0, 1.0]) + np.cumsum(rng.normal(0.0, 0.2, (12, 2)), axis=0)
    states = [truth_at(*p) for p in np.clip(xy, 0.6, 4.4)]
    phi = [nearest_fire_distance(s, geo.distance) for s in states]  # -potential: path minus radius
    shaped = [reward(a, b, cfg, geo.distance)[1]["progress"] for a, b in zip(states, states[1:])]
    for f, d0, d1 in zip(shaped, phi, phi[1:]):
        assert f == pytest.approx(d0 - cfg.gamma * d1)
    # discounted, the terms telescope: sum_t gamma^t F_t = d_0 - gamma^T d_T
    T = len(shaped)
    assert sum(cfg.gamma**t * f for t, f in enumerate(shaped)) == pytest.approx(
        phi[0] - cfg.gamma**T * phi[T]
    )


@pytest.mark.parametrize("mode, shut", [("closed", True), ("schedule", False)])
def test_static_occupancy_holds_doors_that_never_move(mode, shut):
    from fireugv.sim.world import World

    walls = corridor()["walls"] + [
        {"from": [5, 0], "to": [5, 1.0]},
        {"from": [5, 2.0], "to": [5, 3]},
    ]
    door = {"center": [5, 1.5], "yaw": math.pi / 2, "width": 1.0, "mode": mode}
    data = corridor(walls=walls, doors=[door], fire_zones=[{"center": [2.5, 1.5], "size": [1, 1]}])
    world = World(make_map(data))
    try:
        world.reset(seed=0)
        occ = world.static_occupancy()
        (r, c), _ = world.spec.grid.world_to_cell(np.array([5.0, 1.5]))  # the door's gap
        assert occ[r, c] == shut
        fires, _ = world.spec.grid.world_to_cell(world.truth().fires.position)
        assert not occ[fires[:, 0], fires[:, 1]].any()  # fires are not static
    finally:
        world.close()


def test_env_with_geodesic_shaping_pays_other_progress():
    maps = ROOT / "maps" / "train" / "rooms_a.yaml"
    cfg = override(EnvConfig(), {"reward": {"shaping": "geodesic"}})
    actions = [Action.FORWARD] * 6 + [Action.TURN_LEFT] * 3 + [Action.FORWARD] * 6
    progress = {}
    for name, config in [("paper", EnvConfig()), ("geodesic", cfg)]:
        env = gym.make("FireUGV-v0", maps=maps, config=config, pose="ground_truth")
        env.reset(seed=3)
        assert (env.unwrapped.distance is None) == (name == "paper")
        progress[name] = [env.step(a)[4]["reward_terms"]["progress"] for a in actions]
        env.close()
    assert set(progress["paper"]) <= {0.0, 1.0}
    assert progress["geodesic"] != progress["paper"]
    assert not set(progress["geodesic"]) <= {0.0, 1.0}
