"""The observation's channels: each coarse channel draws known pixels from a known belief, the
vector inputs say what they should, the names are checked, and the observation is a function of
the belief alone."""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from conftest import ROOT

import fireugv  # noqa: F401
from fireugv.channels import CoarseChannels, CoarseMap
from fireugv.config import EnvConfig, ObservationConfig
from fireugv.errors import ConfigError
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.observation import UNKNOWN, ObservationBuilder
from fireugv.types import Belief

FINE = GridSpec(-8.0, -8.0, 0.1, 160, 160)  # 16 m at 0.1 m: 32 coarse cells of 0.5 m
ALL = ("occupancy", "heat", "coarse_occupancy", "coarse_heat", "coarse_unsearched", "trail",
       "cost_to_go")


def belief(pose=None, occupancy=None, heat=None, searched=None) -> Belief:
    pose = Pose2(0.0, 0.0, 0.0) if pose is None else pose
    occ = np.full(FINE.shape, 0, np.uint8) if occupancy is None else occupancy
    return Belief(occ, np.zeros(FINE.shape, np.uint8) if heat is None else heat, FINE, pose,
                  np.zeros(FINE.shape, bool) if searched is None else searched)  # fmt: skip


def cfg(**kw) -> ObservationConfig:
    return dataclasses.replace(ObservationConfig(), channels=ALL, **kw)


def pixel_of(x: float, y: float, size: int = 64, cell: float = 0.5) -> tuple[int, int]:
    """The crop pixel of robot-frame (x ahead, y left) for a robot at the origin facing +x."""
    return int(size / 2 - x / cell), int(size / 2 - y / cell)


def test_coarse_occupancy_keeps_a_thin_wall_and_shows_unknown_beyond_the_map():
    occ = np.zeros(FINE.shape, np.uint8)
    occ[:, 120] = 255  # a 0.1 m wall at x = 4.0-4.1 m
    out = CoarseChannels(cfg()).draw(belief(occupancy=occ), 0)["coarse_occupancy"]
    r, c = pixel_of(4.25, 0.0)
    assert out[r, c] == 255  # max-pooled: the wall is a wall at 0.5 m
    assert out[pixel_of(2.25, 0.0)] == 0  # free floor
    assert out[pixel_of(12.0, 0.0)] == UNKNOWN  # beyond the 16 m map
    # heading-up: turned left by 90 degrees, the wall (at +x) is on the robot's right
    turned = CoarseChannels(cfg()).draw(belief(Pose2(0.0, 0.0, np.pi / 2), occupancy=occ), 0)
    assert turned["coarse_occupancy"][pixel_of(0.0, -4.25)] == 255


def test_coarse_heat_keeps_a_lone_hot_cell_at_full_heat():
    heat = np.zeros(FINE.shape, np.uint8)
    heat[80 + 23, 80 + 31] = 250  # one 0.1 m cell at (3.1, 2.3)
    out = CoarseChannels(cfg()).draw(belief(heat=heat), 0)["coarse_heat"]
    assert out.max() == 250 and out[pixel_of(3.25, 2.25)] == 250
    assert (out > 0).sum() == 1


def test_unsearched_is_the_share_of_floor_the_camera_has_not_looked_at():
    occ = np.zeros(FINE.shape, np.uint8)
    searched = np.zeros(FINE.shape, bool)
    block = (slice(80, 85), slice(90, 95))  # the coarse cell at x 1.0-1.5, y 0-0.5
    searched[block] = True
    searched[80:85, 90:92] = False  # 10 of its 25 cells still to search
    occ[80:85, 94] = 255  # 5 of its cells are wall, not floor: 10 of 20 floor cells left
    searched[80:85, 94] = False
    out = CoarseChannels(cfg()).draw(belief(occupancy=occ, searched=searched), 0)
    todo = out["coarse_unsearched"]
    assert todo[pixel_of(1.25, 0.25)] == round(255 * 10 / 25)  # share of the cell's 25 cells
    assert todo[pixel_of(3.25, 0.25)] == 255  # nothing searched there
    # no searched mask (a LiDAR-only robot): all floor still to search
    none = CoarseChannels(cfg()).draw(dataclasses.replace(belief(), searched=None), 0)
    assert none["coarse_unsearched"][pixel_of(1.25, 0.25)] == 255


def test_cost_to_go_falls_toward_the_floor_still_to_search():
    """A corridor along x (free, walls 0.4 m thick, unknown beyond): its floor past x = 3 m is
    unsearched, and its west end at x = -6 m opens onto unknown. From the robot at x = 0 the field
    falls eastward, is 0 on the unsearched floor and 255 on walls and the unknown."""
    occ = np.full(FINE.shape, UNKNOWN, np.uint8)
    rows = lambda y0, y1: slice(int((y0 + 8) * 10), int((y1 + 8) * 10))  # noqa: E731
    cols = slice(int((-6 + 8) * 10), int((7 + 8) * 10))
    occ[rows(-0.6, 0.6), cols] = 0
    occ[rows(-1.0, -0.6), cols] = occ[rows(0.6, 1.0), cols] = 255
    occ[rows(-1.0, 1.0), int((7 + 8) * 10) : int((7.4 + 8) * 10)] = 255  # closed east end
    searched = np.zeros(FINE.shape, bool)
    searched[:, : int((3 + 8) * 10)] = True
    out = CoarseChannels(cfg()).draw(belief(occupancy=occ, searched=searched), 0)["cost_to_go"]
    along = [int(out[pixel_of(x, 0.25)]) for x in (0.25, 1.25, 2.25)]
    assert along[0] > along[1] > along[2] > 0, along
    assert out[pixel_of(4.25, 0.25)] == 0 and out[pixel_of(6.25, 0.25)] == 0
    assert out[pixel_of(0.25, 0.75)] == 255 and out[pixel_of(0.25, 3.25)] == 255  # wall, unknown
    # 3 m to the unsearched floor against 6 m to the west end: about 3 m of the 32 m scale
    assert abs(along[0] - 254 * 2.75 / 32) < 254 * 0.6 / 32
    west = [int(out[pixel_of(x, 0.25)]) for x in (-3.25, -4.75)]
    assert west[0] > west[1], west  # west of the middle, downhill is the open end


def test_the_trail_fades_over_trail_steps_and_reset_clears_it():
    ch = CoarseChannels(cfg(trail_steps=10))
    ch.draw(belief(Pose2(1.2, 0.2, 0.0)), 0)  # visited at step 0
    for step in range(1, 5):
        out = ch.draw(belief(Pose2(0.0, 0.0, 0.0)), step)["trail"]
    assert out[pixel_of(0.25, 0.25)] == 255  # where it is now (the cell at 0-0.5 m, 0-0.5 m)
    assert out[pixel_of(1.25, 0.25)] == round(255 * (1 - 4 / 10))  # left 4 steps ago
    assert (out > 0).sum() == 2
    for step in range(5, 12):
        out = ch.draw(belief(Pose2(0.0, 0.0, 0.0)), step)["trail"]
    assert out[pixel_of(1.25, 0.25)] == 0  # more than 10 steps ago
    ch.reset()
    out = ch.draw(belief(Pose2(-3.0, 0.0, 0.0)), 0)["trail"]
    assert (out > 0).sum() == 1


def test_channel_and_vector_names_are_checked():
    with pytest.raises(ConfigError, match="channels.*'sonar'"):
        CoarseChannels(dataclasses.replace(ObservationConfig(), channels=("occupancy", "sonar")))
    with pytest.raises(ConfigError, match="channels"):
        CoarseChannels(dataclasses.replace(ObservationConfig(), channels=("heat", "heat")))
    with pytest.raises(ConfigError, match="vector"):
        ObservationBuilder(dataclasses.replace(ObservationConfig(), vector=("velocity", "gps")))
    with pytest.raises(ConfigError, match="coarse_cell"):
        CoarseMap(dataclasses.replace(ObservationConfig(), coarse_cell=0.33), FINE)


def test_vector_inputs_and_the_default_observation_is_the_papers():
    b = ObservationBuilder(dataclasses.replace(cfg(), vector=("velocity", "prev_action", "time_left")),
                           max_steps=500)  # fmt: skip
    obs = b.observe(belief(), (0.2, -0.1), 100, 3)
    assert list(obs) == [*ALL, "velocity", "prev_action", "time_left"]
    assert obs["prev_action"].tolist() == [0, 0, 0, 1, 0] and np.allclose(obs["time_left"], [0.8])
    assert np.allclose(obs["velocity"], [0.2, -0.1])
    assert not b.observe(belief(), (0.0, 0.0), 0, None)["prev_action"].any()
    paper = ObservationBuilder(ObservationConfig())
    plain = paper.build(belief().occupancy, belief().heat, FINE, Pose2(), (0.2, -0.1))
    obs = paper.observe(belief(), (0.2, -0.1), 7, 1)
    assert list(obs) == ["occupancy", "heat", "velocity"]
    for k, v in plain.as_dict().items():
        assert np.array_equal(obs[k], v) and obs[k].dtype == v.dtype


def test_the_observation_is_a_function_of_the_belief_alone():
    """An env with every channel: a second builder fed only the belief, the odometry's velocity,
    the step and the action taken gives the same observation every step (trail included)."""
    c = dataclasses.replace(EnvConfig(max_steps=60),
                            observation=cfg(vector=("velocity", "prev_action", "time_left")))  # fmt: skip
    env = gym.make("FireUGV-v0", config=c, maps=str(ROOT / "maps" / "train" / "hall_b.yaml"))
    u = env.unwrapped
    assert set(env.observation_space.spaces) == {*ALL, "velocity", "prev_action", "time_left"}
    twin = ObservationBuilder(c.observation, u.heat.prior_u8, c.max_steps)
    obs, _ = env.reset(seed=3)
    twin.reset()
    action, rng = None, np.random.default_rng(0)
    for step in range(40):
        again = twin.observe(u.belief(), tuple(obs["velocity"]), step, action)
        assert obs.keys() == again.keys()
        for k in obs:
            assert np.array_equal(obs[k], again[k]), (step, k)
            assert env.observation_space[k].contains(obs[k]), (step, k)
        action = int(rng.choice([0, 0, 0, 1, 2]))
        obs, *_ = env.step(action)
    assert obs["trail"].max() == 255 and obs["coarse_occupancy"].max() == 255
    env.close()


def test_observation_modules_never_import_the_simulator():
    for name in ("observation.py", "channels.py"):
        tree = ast.parse((Path(fireugv.__file__).parent / name).read_text())
        mods = {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        mods |= {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        assert not any(m.split(".")[0] in ("sim", "oracle", "env", "pybullet") for m in mods), mods


def test_a_new_belief_at_the_same_step_is_drawn_afresh():
    """Two resets in a row both draw at step 0: the second episode's map, not the first's."""
    ch = CoarseChannels(cfg())
    first = ch.draw(belief(), 0)["coarse_occupancy"]
    occ = np.zeros(FINE.shape, np.uint8)
    occ[:, 120] = 255
    second = ch.draw(belief(occupancy=occ), 0)["coarse_occupancy"]
    assert first[pixel_of(4.25, 0.0)] == 0 and second[pixel_of(4.25, 0.0)] == 255
