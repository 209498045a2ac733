"""The DQN's pipeline on an observation of other channels and vector inputs: the env's dict through
the collectors' shared memory, ``obs_to_arrays``, the replay, the learner, a checkpoint, a resume
and the policy, with the forward shield reading occupancy where the config puts it."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import yaml
from test_train import TINY_MAP, tiny_config

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.agent.policy import DQNPolicy, load_checkpoint
from fireugv.config import override
from fireugv.train import Trainer

CHANNELS = ("heat", "trail", "occupancy")  # occupancy last: the shield must find it there
VECTOR = ("velocity", "prev_action", "time_left")  # 2 + 5 + 1


def test_a_run_trains_checkpoints_resumes_and_acts_on_the_configured_observation(tmp_path):
    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    base = tiny_config(str(maps), steps=120, n_envs=2, collectors=1, overlap=False)
    cfg = override(base, {"env": {"observation": {"channels": list(CHANNELS), "vector": list(VECTOR)}},
                          "dqn": {"shield": True, "hidden": 64}})  # fmt: skip
    out = tmp_path / "run"
    Trainer(cfg, out, progress=False).run()
    ck = load_checkpoint(out / "checkpoints" / "last.pt")
    with np.load(out / "checkpoints" / ck["replay_file"]) as z:
        assert z["grid"].shape[2:] == (3, 64, 64) and z["vector"].shape[2:] == (8,)
        assert z["ready"].any() and z["grid"].dtype == np.uint8
    Trainer(override(cfg, {"train": {"steps": 160}}), out, resume=True, progress=False).run()
    assert load_checkpoint(out / "checkpoints" / "last.pt")["step"] == 160
    policy = DQNPolicy(out / "checkpoints" / "last.pt")
    assert policy.net.conv[0].in_channels == 3 and policy.net.fc[0].in_features == 64 * 36 + 8
    assert policy.shield.channel == 2
    env = gym.make("FireUGV-v0", maps=str(maps), config=policy.config.env)
    obs, _ = env.reset(seed=0)
    assert list(obs) == [*CHANNELS, *VECTOR]
    for _ in range(3):
        obs, *_ = env.step(policy.act(obs))
    env.close()
