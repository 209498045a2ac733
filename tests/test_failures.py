"""The failure taxonomy on constructed episodes, and the ground-truth beliefs it is checked with."""

from __future__ import annotations

import numpy as np

from fireugv.failures import (
    NOT_DETECTED,
    NOT_IN_VIEW,
    NOT_PUT_OUT,
    NOT_REACHED,
    OUT_OF_TIME,
    EpisodeWitness,  # fmt: skip
    counts,
)
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.oracle import paint_fires
from fireugv.types import Belief, FireTruth, GroundTruth

SPEC = GridSpec(-5.0, -5.0, 0.1, 100, 100)
FIRE = np.array([[3.0, 0.0]])


def truth(step: int, x: float, burning: bool = True, spraying: bool = False) -> GroundTruth:
    fires = FireTruth(
        FIRE.copy(), np.array([0.3]), np.array([0.5 if burning else 0.0]), np.array([burning])
    )
    return GroundTruth(step, step * 0.25, Pose2(x, 0.0, 0.0), (0.0, 0.0), False, None, fires, 0,
                       spraying, 0.0, 200.0, np.zeros(0), np.zeros((0, 3)))  # fmt: skip


def belief(searched: bool, hot: bool) -> Belief:
    seen = np.zeros(SPEC.shape, bool)
    if searched:
        seen[45:55, 75:90] = True  # the fire's floor at x = 3 m
    heat = np.zeros(SPEC.shape, np.uint8)
    if hot:
        paint_fires(heat, SPEC, FIRE, np.array([0.3]))
    return Belief(np.zeros(SPEC.shape, np.uint8), heat, SPEC, Pose2(), seen)


def run(stages: list[tuple[int, float, bool, bool]], end: GroundTruth, limit: int = 500):
    w = EpisodeWitness(0.25)
    for step, x, searched, hot in stages:
        w.update(truth(step, x), belief(searched, hot), Pose2())
    return w.verdict(end, limit)


def test_each_stage_of_a_failed_episode_is_named():
    far = -4.0
    assert run([(1, far, False, False)], truth(500, far)) == (NOT_IN_VIEW, None)
    assert run([(1, far, True, False)], truth(500, far)) == (NOT_DETECTED, None)
    assert run([(1, far, True, True)], truth(500, far))[0] == NOT_REACHED
    assert run([(1, far, True, True), (2, 2.0, True, True)], truth(500, 2.0))[0] == NOT_PUT_OUT


def test_a_stage_reached_near_the_limit_is_running_out_of_time():
    assert run([(1, -4.0, True, False), (480, -4.0, True, True)], truth(500, -4.0)) == (
        OUT_OF_TIME,
        NOT_REACHED,
    )
    sprayed = truth(500, 2.0, spraying=True)
    w = EpisodeWitness(0.25)
    w.update(truth(1, 2.0), belief(True, True), Pose2())
    w.update(sprayed, belief(True, True), Pose2())
    assert w.verdict(sprayed, 500)[0] == OUT_OF_TIME


def test_a_detected_fire_not_reached_says_whether_the_robot_was_stuck():
    stuck = [(s, -4.0, True, True) for s in range(1, 100)]
    assert run(stuck, truth(300, -4.0)) == (NOT_REACHED, "stuck")


def test_an_episode_with_every_fire_out_has_no_failure():
    assert run([(1, 2.0, True, True)], truth(40, 2.0, burning=False)) == (None, None)
    assert counts([{"failure": NOT_IN_VIEW}, {"failure": None}])[NOT_IN_VIEW] == 1


def test_painted_fires_are_hottest_at_their_centre():
    heat = np.zeros(SPEC.shape, np.uint8)
    paint_fires(heat, SPEC, FIRE, np.array([0.3]))
    (r, c), _ = SPEC.world_to_cell(FIRE[0])
    assert heat[r, c] == heat.max() >= 240 and (heat > 0).sum() > 20
