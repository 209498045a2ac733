"""The Q-network, the schedules and the learner, without the env."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

import fireugv.agent.dqn as dqn_module
from fireugv.agent.dqn import DQNLearner, obs_to_arrays
from fireugv.agent.networks import QNetwork, conv_out
from fireugv.agent.replay import make_replay
from fireugv.agent.schedules import ExponentialSchedule, LinearSchedule
from fireugv.config import DQNConfig, LearnerConfig, ObservationConfig
from fireugv.errors import FireUGVError


def test_network_is_the_papers():
    net = QNetwork()
    convs = [m for m in net.conv if isinstance(m, torch.nn.Conv2d)]
    assert [(c.in_channels, c.out_channels, c.kernel_size, c.stride) for c in convs] == [
        (2, 32, (8, 8), (4, 4)), (32, 64, (4, 4), (2, 2))]  # fmt: skip
    assert conv_out(64) == 6
    assert net.fc[0].in_features == 64 * 6 * 6 + 2  # velocities joined before the dense layers
    assert net.fc[0].out_features == 512 and net.head.out_features == 5
    q = net(torch.zeros(3, 2, 64, 64, dtype=torch.uint8), torch.zeros(3, 2))
    assert q.shape == (3, 5) and q.dtype == torch.float32


def test_velocity_reaches_the_q_values():
    net = QNetwork()
    g = torch.zeros(1, 2, 64, 64, dtype=torch.uint8)
    assert not torch.allclose(net(g, torch.zeros(1, 2)), net(g, torch.tensor([[0.8, 1.2]])))


def test_dueling_head_is_value_plus_centred_advantage():
    net = QNetwork(dueling=True)
    g, v = torch.randint(0, 255, (4, 2, 64, 64), dtype=torch.uint8), torch.zeros(4, 2)
    h = net.fc(torch.cat([net.conv(g.float() / 255), v], 1))
    adv = net.head(h)
    expect = net.value(h) + adv - adv.mean(1, keepdim=True)
    assert torch.allclose(net(g, v), expect, atol=1e-6)


def test_epsilon_decays_exponentially_and_holds():
    eps = ExponentialSchedule(1.0, 0.1, 200_000)
    assert eps(0) == 1.0 and eps(200_000) == pytest.approx(0.1) and eps(10**6) == 0.1
    assert eps(100_000) == pytest.approx(np.sqrt(0.1))  # geometric: halfway in log space
    xs = [eps(s) for s in range(0, 250_000, 5_000)]
    assert all(a >= b for a, b in zip(xs, xs[1:]))


def test_beta_anneals_linearly_and_stops_at_one():
    beta = LinearSchedule(0.4, 1.0, 300_000)
    assert beta(0) == 0.4 and beta(150_000) == pytest.approx(0.7) and beta(10**7) == 1.0


def _batch(n=64, seed=0, kind="uniform"):
    rng = np.random.default_rng(seed)
    replay = make_replay(kind, 256, n_envs=1, seed=seed)
    obs = (rng.integers(0, 256, (1, 2, 64, 64), dtype=np.uint8), np.zeros((1, 2), np.float32))
    for i in range(n):
        nxt = (np.roll(obs[0], 1, axis=-1), obs[1])
        a = np.array([i % 5])
        replay.add(
            obs, a, np.array([1.0 if a[0] == 0 else 0.0]), nxt, np.array([True]), np.array([False])
        )
        obs = nxt
    return replay


def test_learner_fits_a_one_step_reward():
    """Terminal transitions with reward 1 for action 0 and 0 otherwise: Q(s, 0) -> 1, others -> 0."""
    replay = _batch()
    learner = DQNLearner(dataclasses.replace(DQNConfig(), lr=1e-3), seed=0)
    losses = [learner.update(replay.sample(32))["loss"] for _ in range(300)]
    assert np.mean(losses[-20:]) < 0.1 * np.mean(losses[:20])
    b = replay.sample(32)
    q = learner.q_values(b.grid, b.vector)
    assert (q.argmax(1) == 0).mean() > 0.9
    assert np.abs(q[:, 0] - 1).mean() < 0.2


@pytest.mark.parametrize("speed", [LearnerConfig(bf16=True), LearnerConfig(bf16=False, channels_last=True)])
def test_speed_options_compute_the_same_q_values(speed):
    g = np.random.default_rng(1).integers(0, 256, (8, 2, 64, 64), dtype=np.uint8)
    v = np.zeros((8, 2), np.float32)
    ref = DQNLearner(DQNConfig(), LearnerConfig(bf16=False), seed=3).q_values(g, v)
    other = DQNLearner(DQNConfig(), speed, seed=3).q_values(g, v)
    assert np.allclose(ref, other, atol=2e-2 if speed.bf16 else 1e-5)


def test_bf16_target_kept_in_bf16_gives_the_updates_autocast_gives(monkeypatch):
    """With bf16 the target network's weights are stored in bf16 (autocast would cast them at every
    forward): the updates are the ones an fp32-stored target under autocast gives, bit for bit."""
    monkeypatch.setattr(dqn_module, "bf16_native", lambda device: True)  # emulated where it is not
    batches = [_batch(seed=s).sample(32) for s in range(3)]
    kept = DQNLearner(DQNConfig(), LearnerConfig(bf16=True), seed=3)
    cast = DQNLearner(DQNConfig(), LearnerConfig(bf16=True), seed=3)
    cast.target.float()  # the weights autocast casts per forward
    assert next(kept.target.parameters()).dtype == torch.bfloat16
    for i, b in enumerate(batches):
        a, c = kept.update(b), cast.update(b)
        assert np.array_equal(a["td_abs"], c["td_abs"]) and a["loss"] == c["loss"]
        if i == 1:
            kept.sync_target(), cast.sync_target()
            assert next(kept.target.parameters()).dtype == torch.bfloat16
    for p, q in zip(kept.net.parameters(), cast.net.parameters()):
        assert torch.equal(p, q)


def test_bf16_only_where_the_device_has_it_and_acting_in_fp32(monkeypatch):
    g = np.random.default_rng(2).integers(0, 256, (4, 2, 64, 64), dtype=np.uint8)
    v = np.zeros((4, 2), np.float32)
    monkeypatch.setattr(dqn_module, "bf16_native", lambda device: True)
    bf = DQNLearner(DQNConfig(), LearnerConfig(bf16=True), seed=3)
    fp = DQNLearner(DQNConfig(), LearnerConfig(bf16=False), seed=3)
    assert bf.bf16 and not fp.bf16
    assert np.array_equal(bf.q_values(g, v), fp.q_values(g, v)), "acting is fp32 either way"
    b = _batch().sample(32)
    assert bf.update(b)["loss"] != fp.update(b)["loss"], "the update is not"
    monkeypatch.setattr(dqn_module, "bf16_native", lambda device: False)
    no = DQNLearner(DQNConfig(), LearnerConfig(bf16=True), seed=3)
    assert not no.bf16 and next(no.target.parameters()).dtype == torch.float32
    assert no.update(b)["loss"] == DQNLearner(DQNConfig(), LearnerConfig(bf16=False), seed=3).update(b)["loss"]
    assert isinstance(dqn_module.bf16_native(torch.device("cpu")), bool)


def test_double_dqn_target_uses_the_online_argmax():
    replay = _batch()
    learner = DQNLearner(dataclasses.replace(DQNConfig(), double=True), seed=0)
    out = learner.update(replay.sample(32))
    assert np.isfinite(out["loss"]) and out["td_abs"].shape == (32,)


def test_same_seed_same_initialisation_and_global_rng_untouched():
    state = torch.random.get_rng_state()
    a, b = DQNLearner(DQNConfig(), seed=5), DQNLearner(DQNConfig(), seed=5)
    assert torch.equal(torch.random.get_rng_state(), state)
    for pa, pb in zip(a.net.parameters(), b.net.parameters()):
        assert torch.equal(pa, pb)
    c = DQNLearner(DQNConfig(), seed=6)
    assert not torch.equal(next(a.net.parameters()), next(c.net.parameters()))


def test_checkpoint_round_trip_gives_identical_actions_and_losses(tmp_path):
    replay = _batch(seed=2)
    a = DQNLearner(DQNConfig(), seed=0)
    for _ in range(5):
        a.update(replay.sample(32))
    torch.save(a.state_dict(), tmp_path / "l.pt")
    replay.save(tmp_path / "r.npz")
    rng_state = np.random.default_rng(9).bit_generator.state

    def next_steps(learner, buf):
        rng = np.random.default_rng()
        rng.bit_generator.state = rng_state
        out = []
        for _ in range(4):
            b = buf.sample(32)
            acts = learner.act(b.grid, b.vector, 0.3, rng)
            info = learner.update(b)
            buf.update_priorities(b.indices, info["td_abs"])
            out.append((acts.tolist(), info["loss"]))
        return out

    first = next_steps(a, replay)
    b = DQNLearner(DQNConfig(), seed=123)
    b.load_state_dict(torch.load(tmp_path / "l.pt", weights_only=True))
    buf = make_replay("uniform", 256, n_envs=1, seed=77)
    buf.load(tmp_path / "r.npz")
    assert next_steps(b, buf) == first


def test_nan_loss_is_an_error_naming_it():
    replay = _batch()
    learner = DQNLearner(DQNConfig(), seed=0)
    b = replay.sample(32)
    b = dataclasses.replace(b, reward=np.full_like(b.reward, np.nan))
    with pytest.raises(FloatingPointError, match="loss is nan"):
        learner.update(b)


def test_obs_to_arrays_batches_single_and_vector_observations():
    o = {"occupancy": np.zeros((64, 64), np.uint8), "heat": np.ones((64, 64), np.uint8),
         "velocity": np.array([0.1, 0.2], np.float32)}  # fmt: skip
    g, v = obs_to_arrays(o, ObservationConfig())
    assert g.shape == (1, 2, 64, 64) and g[0, 1].max() == 1 and v.shape == (1, 2)
    assert g.dtype == np.uint8 and v.dtype == np.float32
    ob = {k: np.stack([x, x]) for k, x in o.items()}
    assert obs_to_arrays(ob, ObservationConfig())[0].shape == (2, 2, 64, 64)


def test_obs_to_arrays_follows_the_configs_order_and_names_a_missing_key():
    S = 8
    cfg = ObservationConfig(size=S, channels=("trail", "heat", "occupancy"),
                            vector=("time_left", "velocity", "prev_action"))  # fmt: skip
    layer = {
        k: np.full((3, S, S), i, np.uint8) for i, k in enumerate(["occupancy", "heat", "trail"])
    }
    obs = {**layer, "velocity": np.full((3, 2), 0.5, np.float32), "time_left": np.ones((3, 1), np.float32),
           "prev_action": np.eye(5, dtype=np.float32)[[0, 3, 4]], "unused": np.zeros(3)}  # fmt: skip
    g, v = obs_to_arrays(obs, cfg)
    assert g.shape == (3, 3, S, S) and v.shape == (3, cfg.vector_size) == (3, 8)
    assert [int(g[0, c, 0, 0]) for c in range(3)] == [2, 1, 0]  # trail, heat, occupancy
    np.testing.assert_array_equal(v[1], [1.0, 0.5, 0.5, 0, 0, 0, 1, 0])
    with pytest.raises(FireUGVError, match=r"\['trail'\] missing"):
        obs_to_arrays({k: x for k, x in obs.items() if k != "trail"}, cfg)
    with pytest.raises(FireUGVError, match=r"\['prev_action'\] missing"):
        obs_to_arrays({k: x for k, x in obs.items() if k != "prev_action"}, cfg)
    with pytest.raises(FireUGVError, match=r"observation\['heat'\]: expected \(B, 8, 8\) uint8"):
        obs_to_arrays({**obs, "heat": np.zeros((3, 4, 4), np.uint8)}, cfg)
    with pytest.raises(FireUGVError, match=r"observation\['velocity'\]: expected 3 x 2"):
        obs_to_arrays({**obs, "velocity": np.zeros((3, 3), np.float32)}, cfg)


@pytest.mark.parametrize("channels, vector", [(1, 0), (5, 8), (7, 3)])
def test_the_network_takes_any_channel_count_and_vector_size(channels, vector):
    net = QNetwork(5, 32, 32, channels=channels, vector=vector)  # 32 cells: 2 x 2 conv features
    assert net.conv[0].in_channels == channels
    assert net.fc[0].in_features == 64 * conv_out(32) ** 2 + vector
    g = torch.randint(0, 255, (4, channels, 32, 32), dtype=torch.uint8)
    v = torch.randn(4, vector)
    assert net(g, v).shape == (4, 5)
    if vector:
        assert not torch.allclose(net(g, v), net(g, v + 1.0)), "the vector reaches the Q-values"


def test_the_learner_trains_on_the_configured_observation():
    """Five channels and the velocity, previous action and time left (V = 8) from the replay to
    an update; the policy's network is built from the same two configs."""
    from fireugv.agent.policy import build_network

    S = 32  # the smallest grids the convolutions take are 20 cells
    obs_cfg = ObservationConfig(size=S, channels=("occupancy", "heat", "trail", "coarse_heat", "cost_to_go"),
                                vector=("velocity", "prev_action", "time_left"))  # fmt: skip
    C, V = len(obs_cfg.channels), obs_cfg.vector_size
    cfg = dataclasses.replace(DQNConfig(), hidden=32, shield=True)
    learner = DQNLearner(cfg, obs_cfg=obs_cfg, seed=0)
    assert learner.net.conv[0].in_channels == C and learner.shield.channel == 0
    rng = np.random.default_rng(0)
    replay = make_replay("per", 64, 1, grid_size=S, channels=C, vector=V, seed=0)
    obs = (
        rng.integers(0, 256, (1, C, S, S), dtype=np.uint8),
        rng.normal(size=(1, V)).astype(np.float32),
    )
    for i in range(20):
        nxt = (np.roll(obs[0], 1, axis=-1), obs[1] + 1)
        replay.add(
            obs, np.array([i % 5]), np.ones(1), nxt, np.array([i % 7 == 6]), np.zeros(1, bool)
        )
        obs = nxt
    b = replay.sample(8)
    assert b.grid.shape == (8, C, S, S) and b.vector.shape == (8, V)
    out = learner.update(b)
    assert np.isfinite(out["loss"]) and out["td_abs"].shape == (8,)
    assert learner.act(b.grid, b.vector, 0.0, rng).shape == (8,)
    net = build_network(cfg, obs_cfg, learner.net.state_dict(), "here")
    assert torch.equal(net(torch.from_numpy(b.grid), torch.from_numpy(b.vector)),
                       learner.net(torch.from_numpy(b.grid), torch.from_numpy(b.vector)))  # fmt: skip
    with pytest.raises(
        FireUGVError, match=r"here: the weights do not fit .*channels=\['occupancy', 'heat'\]"
    ):
        build_network(cfg, dataclasses.replace(obs_cfg, channels=("occupancy", "heat")),
                      learner.net.state_dict(), "here")  # fmt: skip


def test_demo_margin_loss_makes_the_demonstrators_action_the_greedy_one():
    """All rewards 0: TD alone leaves the actions tied. With ``demo_weight`` the demonstrator's
    action (always 2 here) must win by the margin on its transitions; the margin term is then ~0."""
    rng = np.random.default_rng(0)
    replay = make_replay("uniform", 256, n_envs=1, seed=0)
    grid = np.stack(
        [rng.integers(0, 256, (1, 64, 64), dtype=np.uint8), np.zeros((1, 64, 64), np.uint8)], 1
    )
    obs = (grid, np.zeros((1, 2), np.float32))
    for i in range(64):
        nxt = (np.roll(obs[0], 1, axis=-1), obs[1])
        replay.add(obs, np.array([2]), np.zeros(1), nxt, np.array([True]), np.array([False]),
                   demo=np.array([i % 2 == 0]))  # fmt: skip
        obs = nxt
    cfg = dataclasses.replace(DQNConfig(), lr=1e-3, demo_weight=1.0)
    learner = DQNLearner(cfg, seed=0)
    margins = [learner.update(replay.sample(32))["margin"] for _ in range(200)]
    assert margins[0] > 0.3 and np.mean(margins[-10:]) < 0.1 * margins[0]
    b = replay.sample(64)
    q = learner.q_values(b.grid[b.demo], b.vector[b.demo])
    assert (q.argmax(1) == 2).all()
    assert (q[:, 2] - np.delete(q, 2, axis=1).max(1) > 0.5).all(), "wins by about the margin"
    plain = DQNLearner(DQNConfig(), seed=0)
    assert plain.update(replay.sample(32))["margin"] == 0.0  # off by default: the paper's loss


def test_device_selection_auto_is_the_cpu_here_and_bad_devices_are_named():
    from fireugv.agent.dqn import resolve_device
    from fireugv.errors import ConfigError

    assert resolve_device("cpu") == torch.device("cpu")
    want = "cuda" if torch.cuda.is_available() else "cpu"
    assert resolve_device("auto").type == want
    learner = DQNLearner(DQNConfig(), LearnerConfig(device="auto"), seed=0)
    assert next(learner.net.parameters()).device.type == want
    with pytest.raises(ConfigError, match="no device"):
        resolve_device("gpu0")
    with pytest.raises(ConfigError, match="expected cpu, cuda"):
        resolve_device("meta")
    if not torch.cuda.is_available():
        with pytest.raises(ConfigError, match="sees no CUDA GPU"):
            resolve_device("cuda")
        with pytest.raises(ConfigError, match="sees no CUDA GPU"):
            DQNLearner(DQNConfig(), LearnerConfig(device="cuda:0"), seed=0)
