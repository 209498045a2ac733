"""FireUGV-v0: Gymnasium contract, vector env, reproducibility, reward terms, episode end."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest
from conftest import ROOT, corridor, make_map

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.config import EnvConfig, RewardConfig
from fireugv.errors import ConfigError
from fireugv.geometry import Pose2
from fireugv.reward import GeodesicProgress, StepProgress, episode_end, make_shaping, reward
from fireugv.sim.world import World
from fireugv.types import Action

MAP = str(ROOT / "maps" / "train" / "corridor_a.yaml")


def test_check_env_passes():
    from gymnasium.utils.env_checker import check_env

    env = gym.make("FireUGV-v0", maps=MAP, pose="ground_truth")
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_vector_env_of_two_runs():
    envs = gym.vector.AsyncVectorEnv([lambda: gym.make("FireUGV-v0", maps=MAP) for _ in range(2)])
    obs, info = envs.reset(seed=[1, 2])
    assert obs["occupancy"].shape == (2, 64, 64)
    for _ in range(5):
        obs, r, term, trunc, info = envs.step(np.array([Action.FORWARD, Action.TURN_LEFT]))
    assert r.shape == (2,) and obs["heat"].dtype == np.uint8
    envs.close()


def test_same_seed_same_trajectory_and_rewards():
    actions = [0, 0, 1, 0, 4, 2, 0, 0, 3, 0] * 3

    def run():
        env = gym.make("FireUGV-v0", maps=str(ROOT / "maps" / "train"))
        obs, info = env.reset(seed=7)
        out = [(info["map"], obs["occupancy"].copy())]
        for a in actions:
            obs, r, term, trunc, info = env.step(a)
            out.append(
                (r, obs["occupancy"].copy(), obs["heat"].copy(), env.unwrapped.truth.robot_pose)
            )
        env.close()
        return out

    a, b = run(), run()
    assert a[0][0] == b[0][0]
    for sa, sb in zip(a[1:], b[1:]):
        assert sa[0] == sb[0] and sa[3] == sb[3]
        np.testing.assert_array_equal(sa[1], sb[1])
        np.testing.assert_array_equal(sa[2], sb[2])


def test_render_rgb_array():
    env = gym.make("FireUGV-v0", maps=MAP, render_mode="rgb_array", pose="ground_truth")
    env.reset(seed=0)
    img = env.render()
    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8 and img.std() > 10
    env.close()


@pytest.fixture
def world():
    w = World(make_map(corridor()))
    w.reset(seed=0)
    w.set_fires(np.array([[8.0, 1.5]]), np.array([0.3]), np.array([0.5]))
    yield w
    w.close()


def test_reward_progress_toward_fire(world):
    cfg = RewardConfig()
    world.place_robot(Pose2(3.0, 1.5, 0.0))
    before = world.truth()
    after = world.step(Action.FORWARD)
    total, terms = reward(before, after, cfg)
    assert terms == {"progress": 1.0, "extinguish": 0.0, "step": -0.1, "collision": 0.0}
    assert total == pytest.approx(0.9)
    # moving away is no progress
    world.place_robot(Pose2(3.0, 1.5, np.pi))
    before = world.truth()
    total, terms = reward(before, world.step(Action.FORWARD), cfg)
    assert terms["progress"] == 0.0 and total == pytest.approx(-0.1)
    # geodesic (potential) shaping pays in proportion and can be negative
    geo = dataclasses.replace(cfg, shaping="geodesic")
    world.place_robot(Pose2(3.0, 1.5, np.pi))
    before = world.truth()
    _, terms = reward(before, world.step(Action.FORWARD), geo)
    assert terms["progress"] < 0


def test_each_shaping_name_gives_its_class_and_another_is_refused():
    for name, cls, paths in (("paper", StepProgress, False), ("geodesic", GeodesicProgress, True)):
        shaping = make_shaping(RewardConfig(shaping=name))
        assert type(shaping) is cls and shaping.path_distance is paths
    paper = make_shaping(RewardConfig(progress=1.0, progress_epsilon=0.01))
    assert paper(3.0, 2.5) == 1.0 and paper(3.0, 2.995) == 0.0 and paper(np.inf, 2.0) == 0.0
    geo = make_shaping(RewardConfig(shaping="geodesic", progress=2.0, gamma=0.5))
    assert geo(3.0, 2.0) == 2.0 * (3.0 - 0.5 * 2.0) and geo(3.0, np.inf) == 0.0
    with pytest.raises(ConfigError, match="env.reward.shaping: 'euclid' is not one of paper"):
        make_shaping(RewardConfig(shaping="euclid"))
    with pytest.raises(ConfigError, match="env.reward.shaping"):
        gym.make("FireUGV-v0", maps=MAP, config=EnvConfig(reward=RewardConfig(shaping="euclid")))


def test_reward_collision(world):
    world.place_robot(Pose2(1.0, 1.5, np.pi))  # facing the end wall, 0.93 m away
    before = world.truth()
    for _ in range(6):
        after = world.step(Action.FORWARD)
        total, terms = reward(before, after, RewardConfig())
        before = after
    assert after.collided and terms["collision"] == -1.0


def test_reward_extinguish_and_termination(world):
    world.place_robot(Pose2(7.0, 1.5, 0.0))
    before = world.truth()
    got = []
    for _ in range(20):
        after = world.step(Action.SPRAY)
        total, terms = reward(before, after, RewardConfig())
        got.append((terms["extinguish"], episode_end(after, 500)))
        before = after
        if after.fires.n_burning == 0:
            break
    assert got[-1] == (5.0, (True, False)), "+5 and terminated on the step the last fire goes out"
    assert all(e == 0.0 and not t for e, (t, _) in got[:-1])


def test_explore_pays_for_map_seen_for_the_first_time_only():
    """The search bonus: new LiDAR-mapped area x the weight. Standing still earns next to nothing,
    turning on the spot only fills the gaps between beams once, a new room pays its area."""
    r = dataclasses.replace
    cfg = r(
        EnvConfig(),
        reward=r(RewardConfig(), explore=0.2),
        mapping=r(EnvConfig().mapping, pose="ground_truth"),
    )
    env = gym.make("FireUGV-v0", maps=str(ROOT / "maps" / "train" / "rooms_a.yaml"), config=cfg)
    env.reset(seed=0)
    u = env.unwrapped
    pay = lambda a: env.step(a)[4]["reward_terms"]["explore"]  # noqa: E731
    idle = [pay(Action.IDLE) for _ in range(10)]
    assert sum(idle[5:]) < 0.2 * 0.5  # under 0.5 m^2 of range noise
    turns = [pay(Action.TURN_LEFT) for _ in range(40)]
    assert sum(turns[20:]) < 0.25 * sum(turns[:20])  # dries up: bounded, not a loop to farm
    u.world.place_robot(Pose2(12.0, 6.5, 0.0))  # into the far room, never seen from the spawn
    before = u.occupancy.seen.sum()
    got = pay(Action.IDLE)
    area = (u.occupancy.seen.sum() - before) * u.occupancy.spec.resolution**2
    assert area > 5.0 and got == pytest.approx(0.2 * area)
    assert pay(Action.IDLE) < 0.2 * 0.5  # and only once
    env.close()
    # the paper's reward has no such term
    assert "explore" not in reward(u.truth, u.truth, RewardConfig(), new_area=3.0)[1]


def test_camera_search_bonus_pays_for_floor_looked_at_first_and_follows_the_camera_period():
    """``explore_source: camera``: the bonus is the heat grid's newly searched area x the weight,
    0 on steps the camera does not run; a bad source is a named config error."""
    r = dataclasses.replace
    cfg = r(EnvConfig(), camera_period=2,
            reward=r(RewardConfig(), explore=0.2, explore_source="camera"),
            mapping=r(EnvConfig().mapping, pose="ground_truth"),
            perception=r(EnvConfig().perception, l_prior=-1.4))  # fmt: skip
    env = gym.make("FireUGV-v0", maps=str(ROOT / "maps" / "train" / "rooms_a.yaml"), config=cfg)
    env.reset(seed=0)
    u = env.unwrapped
    res2 = u.occupancy.spec.resolution**2
    pays, fresh = [], []
    for _ in range(24):
        before = u.heat.searched.sum()
        pays.append(env.step(Action.TURN_LEFT)[4]["reward_terms"]["explore"])
        fresh.append((u.heat.searched.sum() - before) * res2)
    assert pays == pytest.approx([0.2 * a for a in fresh])
    odd = [p for p, t in zip(pays, range(1, 25)) if t % 2]  # steps 1, 3, ...: no camera frame
    assert sum(pays) > 2.0 and not any(odd)
    u.world.place_robot(Pose2(12.0, 6.5, 0.0))  # the far room: LiDAR and camera both see it new
    env.step(Action.IDLE)
    assert env.step(Action.IDLE)[4]["reward_terms"]["explore"] > 0.2 * 1.0
    env.close()
    with pytest.raises(ConfigError, match="explore_source"):
        gym.make(
            "FireUGV-v0", maps=MAP, config=r(cfg, reward=r(cfg.reward, explore_source="sonar"))
        )


def test_truncation_at_the_step_limit():
    env = gym.make("FireUGV-v0", maps=MAP, config=EnvConfig(max_steps=5), pose="ground_truth")
    env.reset(seed=0)
    flags = [env.step(Action.IDLE)[2:4] for _ in range(5)]
    assert flags[:4] == [(False, False)] * 4 and flags[4] == (False, True)
    env.close()


def test_options_select_ablations():
    env = gym.make(
        "FireUGV-v0",
        maps=MAP,
        fusion="rgb_only",
        pose="ground_truth",
        smoke=0.0,
        doors="open",
        carts=2,
    )
    _, info = env.reset(seed=0)
    u = env.unwrapped
    assert info["fusion"] == "rgb_only" and info["pose_source"] == "ground-truth pose (oracle)"
    assert u.cfg.sim.smoke.level == 0.0 and u.cfg.sim.doors.behaviour == "open"
    assert u.cfg.sim.carts.per_loop == 2 and len(u.world.carts) == 2 * len(u.world.spec.carts)
    env.close()


def test_info_values_keep_their_type_so_vector_envs_can_stack_them(tmp_path):
    """One sub-env reaches the fire, the other does not: every info field stacks (a None that
    turns into an int broke AsyncVectorEnv's info arrays mid-training)."""
    import yaml
    from test_train import TINY_MAP

    (tmp_path / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    make = lambda: gym.make("FireUGV-v0", maps=str(tmp_path / "tiny.yaml"), pose="ground_truth")  # noqa: E731
    envs = gym.vector.SyncVectorEnv([make, make])
    _, info0 = envs.reset(seed=[0, 1])
    reached = False
    for _ in range(12):
        _, _, _, _, info = envs.step(np.array([Action.FORWARD, Action.TURN_LEFT]))
        reached |= bool(info["reached_fire"][0])
    assert reached and not info["reached_fire"][1]
    assert info["reached_step"][0] > 0 and info["reached_step"][1] == -1
    single = make().unwrapped
    _, first = single.reset(seed=0)
    _, _, _, _, later = single.step(0)
    assert {k: type(v) for k, v in first.items() if k != "reward_terms"} == {
        k: type(v) for k, v in later.items() if k != "reward_terms"}  # fmt: skip
    envs.close()
