"""The forward shield: which crops block FORWARD, and that acting and the learner's target obey it."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
import torch

from fireugv.agent.dqn import DQNLearner
from fireugv.agent.policy import FORMAT, DQNPolicy
from fireugv.agent.shield import ForwardShield, NoShield, shield_for
from fireugv.config import DQNConfig, ObservationConfig, RunConfig, override, to_dict
from fireugv.errors import ConfigError
from fireugv.types import Action

SHIELDED = dataclasses.replace(DQNConfig(), shield=True)


def crop(ahead: float | None = None, left: float = 0.0, value: int = 255) -> np.ndarray:
    """A free 64 x 0.125 m occupancy crop, with one cell of ``value`` at (ahead, left) metres."""
    occ = np.zeros((64, 64), np.uint8)
    if ahead is not None:
        row, col = int(round(32 - 0.5 - ahead / 0.125)), int(round(32 - 0.5 - left / 0.125))
        occ[row, col] = value
    return occ


def grids(*occs) -> np.ndarray:
    return np.stack([np.stack([o, np.zeros_like(o)]) for o in occs])


def test_an_obstacle_in_the_path_ahead_blocks_forward_only():
    s = ForwardShield(64, 0.125)
    blocked = s.forward_blocked(np.stack([
        crop(0.4), crop(0.65), crop(0.4, left=0.2), crop(0.4, left=-0.2),  # in the path
        crop(), crop(1.5), crop(0.4, left=0.6), crop(-0.5),  # clear, far, beside, behind
        crop(0.4, value=128), crop(0.4, value=120),  # unknown, likelier free
    ]))  # fmt: skip
    assert blocked.tolist() == [True] * 4 + [False] * 6
    allowed = s.allowed(grids(crop(0.4), crop()))
    assert allowed.tolist() == [[False, True, True, True, True], [True] * 5]


def test_random_actions_are_uniform_over_the_allowed_ones():
    allowed = np.array([[False, True, True, True, True]] * 20000)
    a = ForwardShield.random_actions(allowed, np.random.default_rng(0))
    counts = np.bincount(a, minlength=5)
    assert counts[0] == 0 and np.all(np.abs(counts[1:] / 20000 - 0.25) < 0.02)


def test_no_shield_allows_every_action_and_masks_nothing():
    s = shield_for(DQNConfig(), ObservationConfig())
    assert isinstance(s, NoShield) and isinstance(
        shield_for(SHIELDED, ObservationConfig()), ForwardShield
    )
    wall = grids(crop(0.4), crop(), crop(0.1, value=255))  # an obstacle right ahead blocks nothing
    assert not s.forward_blocked(wall[:, 0]).any()
    assert s.allowed(wall).tolist() == [[True] * 5] * 3
    a = s.random_actions(np.ones((20000, 5), bool), np.random.default_rng(0))
    counts = np.bincount(a, minlength=5)
    assert np.all(np.abs(counts / 20000 - 0.2) < 0.02)  # uniform over all five
    # the unshielded learner acts as it would without any mask: greedy FORWARD into the wall
    learner = DQNLearner(DQNConfig())
    _forward_loving(learner)
    vel = np.zeros((3, 2), np.float32)
    assert learner.act(wall, vel, 0.0, np.random.default_rng(0)).tolist() == [Action.FORWARD] * 3


def _forward_loving(learner: DQNLearner) -> None:
    """Q = (10, 0, 0, 0, 0) everywhere, in both nets: FORWARD is greedy wherever it is allowed."""
    for net in (learner.net, learner.target):
        with torch.no_grad():
            for p in net.parameters():
                p.zero_()
            net.head.bias[0] = 10.0


def test_shielded_acting_never_drives_into_a_mapped_obstacle():
    rng = np.random.default_rng(0)
    wall, free = grids(*[crop(0.4)] * 200), grids(*[crop()] * 200)
    v = np.zeros((200, 2), np.float32)
    on, off = DQNLearner(SHIELDED, seed=0), DQNLearner(DQNConfig(), seed=0)
    _forward_loving(on), _forward_loving(off)
    for eps in (0.0, 0.5, 1.0):
        assert not (on.act(wall, v, eps, rng) == Action.FORWARD).any()
    assert (on.act(free, v, 0.0, rng) == Action.FORWARD).all()
    assert (off.act(wall, v, 0.0, rng) == Action.FORWARD).all()
    assert not (on.random_actions(wall, rng) == Action.FORWARD).any()


def test_the_target_maxes_over_the_actions_allowed_in_the_next_state():
    n = 8
    batch = SimpleNamespace(
        grid=grids(*[crop()] * n), vector=np.zeros((n, 2), np.float32),
        next_grid=grids(*[crop(0.4)] * (n // 2), *[crop()] * (n // 2)),
        next_vector=np.zeros((n, 2), np.float32), action=np.full(n, int(Action.IDLE)),
        reward=np.zeros(n, np.float32), discount=np.ones(n, np.float32),
        weights=np.ones(n, np.float32), demo=np.zeros(n, bool),
    )  # fmt: skip
    for cfg, expect in ((SHIELDED, [0.0] * 4 + [10.0] * 4), (DQNConfig(), [10.0] * n)):
        learner = DQNLearner(cfg, seed=0)
        _forward_loving(learner)
        td = learner.update(batch)["td_abs"]  # Q(s, IDLE) = 0 before the step: |td| = the target
        assert np.allclose(td, expect)


def test_a_policy_with_a_shielded_config_obeys_it(tmp_path):
    cfg = override(RunConfig(), {"dqn": {"shield": True, "eval_epsilon": 0.0}})
    learner = DQNLearner(cfg.dqn, seed=0)
    _forward_loving(learner)
    path = tmp_path / "p.pt"
    torch.save({"format": FORMAT, "net": learner.net.state_dict(), "config": to_dict(cfg),
                "step": 0, "version": "test", "commit": "test"}, path)  # fmt: skip
    policy = DQNPolicy(path)
    obs = {"heat": np.zeros((64, 64), np.uint8), "velocity": np.zeros(2, np.float32)}
    assert policy.act({**obs, "occupancy": crop()}) == Action.FORWARD
    assert policy.act({**obs, "occupancy": crop(0.4)}) != Action.FORWARD
    policy.epsilon = 1.0
    assert all(policy.act({**obs, "occupancy": crop(0.4)}) != Action.FORWARD for _ in range(100))


def test_the_margin_loss_stays_non_negative_where_the_demonstrator_drove_into_a_blocked_crop():
    """A* reads the full-resolution map, the shield the crop: they can disagree. Where A* drove
    FORWARD in a crop the shield blocks, the margin term must not go negative (it would then push
    Q(s, FORWARD) up without bound)."""
    n = 16
    batch = SimpleNamespace(
        grid=grids(*[crop(0.4)] * n), vector=np.zeros((n, 2), np.float32),
        next_grid=grids(*[crop()] * n), next_vector=np.zeros((n, 2), np.float32),
        action=np.full(n, int(Action.FORWARD)), reward=np.zeros(n, np.float32),
        discount=np.zeros(n, np.float32), weights=np.ones(n, np.float32), demo=np.ones(n, bool),
    )  # fmt: skip
    learner = DQNLearner(dataclasses.replace(SHIELDED, demo_weight=1.0, lr=1e-3), seed=0)
    margins = [learner.update(batch)["margin"] for _ in range(30)]
    assert min(margins) >= 0.0
    q = learner.q_values(batch.grid, batch.vector)
    assert np.abs(q).max() < 5.0


def test_a_path_from_the_centre_catches_a_gap_narrower_than_the_robot():
    """Doorway edges 0.22 m either side, level with the robot's front half: outside a path that
    starts beyond its body, inside one that starts at its centre."""
    occ = np.maximum(crop(0.06, left=0.22), crop(0.06, left=-0.22))
    assert not ForwardShield(64, 0.125).forward_blocked(occ[None])[0]
    assert ForwardShield(64, 0.125, start=0.0).forward_blocked(occ[None])[0]
    assert not ForwardShield(64, 0.125, start=0.0).forward_blocked(crop(-0.2)[None])[0]  # behind
    cfg = dataclasses.replace(SHIELDED, shield_start=0.0)
    learner = DQNLearner(cfg, seed=0)
    assert learner.shield.rows == slice(26, 33)  # from the centre row, as far ahead as before
    assert ForwardShield(64, 0.125).rows == slice(26, 30)


def test_the_shield_reads_the_occupancy_channel_wherever_the_config_puts_it(tmp_path):
    """Occupancy third of four channels: a wall there blocks FORWARD, one in any other channel
    does not; acting, the learner's targets and a policy read it there. No occupancy channel
    with the shield on is a ConfigError naming both fields."""
    obs_cfg = ObservationConfig(channels=("heat", "trail", "occupancy", "coarse_heat"))
    shield = shield_for(SHIELDED, obs_cfg)
    assert shield.channel == 2

    def four(at: int, occ: np.ndarray) -> np.ndarray:
        g = np.zeros((4, 64, 64), np.uint8)
        g[at] = occ
        return g

    wall = np.stack([four(c, crop(0.4)) for c in range(4)])
    assert shield.allowed(wall)[:, Action.FORWARD].tolist() == [True, True, False, True]
    learner = DQNLearner(SHIELDED, obs_cfg=obs_cfg, seed=0)
    _forward_loving(learner)
    acts = learner.act(wall, np.zeros((4, 2), np.float32), 0.0, np.random.default_rng(0))
    assert (acts == Action.FORWARD).tolist() == [True, True, False, True]
    cfg = override(RunConfig(), {"dqn": {"shield": True, "eval_epsilon": 0.0},
                                 "env": {"observation": {"channels": list(obs_cfg.channels)}}})  # fmt: skip
    learner = DQNLearner(cfg.dqn, obs_cfg=cfg.env.observation, seed=0)
    _forward_loving(learner)
    torch.save({"format": FORMAT, "net": learner.net.state_dict(), "config": to_dict(cfg),
                "step": 0, "version": "test", "commit": "test"}, tmp_path / "p.pt")  # fmt: skip
    policy = DQNPolicy(tmp_path / "p.pt")
    obs = {k: np.zeros((64, 64), np.uint8) for k in obs_cfg.channels} | {
        "velocity": np.zeros(2, np.float32)
    }
    assert policy.act(obs) == Action.FORWARD
    assert policy.act({**obs, "heat": crop(0.4)}) == Action.FORWARD
    assert policy.act({**obs, "occupancy": crop(0.4)}) != Action.FORWARD
    with pytest.raises(
        ConfigError, match=r"dqn.shield.*env.observation.channels \['heat', 'trail'\]"
    ):
        shield_for(SHIELDED, ObservationConfig(channels=("heat", "trail")))
    assert isinstance(shield_for(DQNConfig(), ObservationConfig(channels=("heat",))), NoShield)
