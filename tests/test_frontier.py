"""The way to the nearest floor still to search (``fireugv.mapping.frontier``) and its border mark."""

from __future__ import annotations

import dataclasses
import math

import gymnasium as gym
import numpy as np
import pytest
from conftest import ROOT

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.agent.frontier_baseline import FrontierBaseline
from fireugv.config import ObservationConfig
from fireugv.errors import ConfigError
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.mapping.frontier import search_exit
from fireugv.observation import UNKNOWN, ObservationBuilder
from fireugv.train import load_run_config

SPEC = GridSpec(-10.0, -10.0, 0.1, 400, 400)
XS, YS = SPEC.cell_centers()
HALF = 4.0  # the default 64 x 0.125 m window


def box(x0, x1, y0, y1):
    """Cell mask of the axis-aligned box [x0, x1] x [y0, y1] [m]."""
    return ((XS[None, :] >= x0) & (XS[None, :] <= x1)) & ((YS[:, None] >= y0) & (YS[:, None] <= y1))


def l_corridor():
    """A mapped, searched L: east along y = 0 to x = 6, then north to y = 15, unknown beyond."""
    occ = np.full(SPEC.shape, UNKNOWN, np.uint8)
    occ[box(-1.5, 7.5, -1.5, 1.5) | box(4.5, 7.5, -1.5, 16.5)] = 255  # walls round the floor
    floor = box(-1.0, 7.0, -1.0, 1.0) | box(5.0, 7.0, -1.0, 15.0)
    occ[floor] = 0
    occ[box(5.0, 7.0, 15.0, 16.5)] = UNKNOWN  # the corridor's unmapped end: the frontier
    return occ, floor.copy()  # everything mapped has been searched


def test_exit_follows_the_path_round_the_corner_not_the_straight_line():
    occ, searched = l_corridor()
    found = search_exit(occ, searched, SPEC, Pose2(0.0, 0.0, 0.0), HALF)
    assert found is not None
    (ex, ey), (gx, gy) = found
    assert 5.0 <= gx <= 7.0 and 14.0 <= gy <= 15.1, "the goal is the frontier at the corridor's end"
    assert abs(ey) < 1.0 and ex > HALF - 0.3, "it leaves the window east, along the first leg"
    # the straight line to the goal points 65-70 degrees left; the exit is straight ahead
    assert math.degrees(math.atan2(gy, gx)) > 60 and abs(math.atan2(ey, ex)) < math.radians(15)


def test_exit_is_in_the_window_frame_and_none_once_the_goal_is_in_view():
    occ, searched = l_corridor()
    # facing north from the corner's start the exit is ahead; the window turns with the robot
    (ex, ey), _ = search_exit(occ, searched, SPEC, Pose2(6.0, 2.0, math.pi / 2), HALF)
    assert 5.0 <= ex <= 7.0 and ey > 2.0 + HALF - 0.3
    # 2 m from the frontier the goal is inside the window: the crop shows it, no mark needed
    assert search_exit(occ, searched, SPEC, Pose2(6.0, 13.0, 0.0), HALF) is None
    # nothing left to search: no goal anywhere
    occ[occ == UNKNOWN] = 255
    assert search_exit(occ, searched, SPEC, Pose2(0.0, 0.0, 0.0), HALF) is None


def test_unsearched_floor_is_a_goal_and_specks_are_not():
    occ, searched = l_corridor()
    occ[occ == UNKNOWN] = 255  # fully mapped: only the camera's searching is left
    searched[box(5.0, 7.0, 10.0, 12.0)] = False  # a patch the camera never looked at
    searched[box(2.0, 2.45, 0.3, 0.75)] = False  # a 0.45 m speck by the way: one whole block
    found = search_exit(occ, searched, SPEC, Pose2(-0.5, 0.0, 0.0), HALF)
    assert found is not None
    _, (gx, gy) = found
    assert 5.0 <= gx <= 7.0 and 9.5 <= gy <= 12.0, "the patch, not the speck on the way"


def test_blocked_way_is_not_a_way():
    occ, searched = l_corridor()
    occ[box(2.5, 3.0, -1.0, 1.0)] = 255  # a wall across the first leg
    assert search_exit(occ, searched, SPEC, Pose2(0.0, 0.0, 0.0), HALF) is None


def test_border_search_marks_the_exit_bearing_with_unsearched_floors_heat():
    occ, searched = l_corridor()
    # all the floor searched and clear: the goal is a frontier cell at 0 heat, and the mark
    # still shows, at the heat unsearched floor has (the grid's prior)
    heat = np.zeros(SPEC.shape, np.uint8)
    cfg = dataclasses.replace(ObservationConfig(), border_search=True)
    on, off = ObservationBuilder(cfg, unsearched_u8=26), ObservationBuilder(ObservationConfig())
    pose = Pose2(0.0, 0.0, 0.0)
    marked = on.build(occ, heat, SPEC, pose, (0.0, 0.0), searched).heat
    plain = off.build(occ, heat, SPEC, pose, (0.0, 0.0), searched).heat
    diff = np.argwhere(marked != plain)
    assert len(diff) == 1, "one border pixel"
    (r, c), n = diff[0], cfg.size
    assert r == 0 and abs(c - n / 2) <= 2, "top edge, straight ahead (the way east)"
    assert marked[r, c] == 26
    # turned to face north, the way east is on the right edge
    marked = on.build(occ, heat, SPEC, Pose2(0.0, 0.0, math.pi / 2), (0.0, 0.0), searched).heat
    plain = off.build(occ, heat, SPEC, Pose2(0.0, 0.0, math.pi / 2), (0.0, 0.0), searched).heat
    ((r, c),) = np.argwhere(marked != plain)
    assert c == n - 1 and abs(r - n / 2) <= 2
    with pytest.raises(ValueError, match="searched mask"):
        on.build(occ, heat, SPEC, pose, (0.0, 0.0))
    # without a heat-grid prior, unsearched floor is 0 heat and the mark would not show
    with pytest.raises(ConfigError, match="border_search.*perception.l_prior above"):
        ObservationBuilder(cfg)


def test_env_passes_the_heat_grids_searched_mask_to_the_border_mark():
    """FireUGV-v0 with ``border_search``: the mark is drawn from the env's own belief, and it is
    the only difference from the same observation without it."""
    cfg = load_run_config(
        str(ROOT / "configs" / "main.yaml"),
        {"env": {"observation": {"heat_crop": "max", "border_search": True}}},
    ).env
    assert cfg.observation.border_search
    env = gym.make("FireUGV-v0", config=cfg, maps=str(ROOT / "maps" / "train" / "hall_b.yaml"))
    u, astar = env.unwrapped, FrontierBaseline()
    obs, _ = env.reset(seed=0)
    off = ObservationBuilder(dataclasses.replace(cfg.observation, border_search=False))
    assert u.builder.unsearched_u8 == u.heat.prior_u8 > 0
    marks = 0
    for _ in range(60):  # A* drives it out of its first room (the first mark is at step 38)
        obs, *_ = env.step(astar.act(obs, u.belief()))
        plain = off.build(u.occupancy.as_uint8(), u.heat.as_uint8(), u.occupancy.spec,
                          u.pose_estimate, (0.0, 0.0)).heat  # fmt: skip
        diff = np.argwhere(obs["heat"] != plain)
        assert len(diff) <= 1
        marks += len(diff)
        for r, c in diff:
            assert r in (0, cfg.observation.size - 1) or c in (0, cfg.observation.size - 1)
            assert obs["heat"][r, c] == u.heat.prior_u8
    env.close()
    assert marks, "the way to floor not yet searched leaves the window"
