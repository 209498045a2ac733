"""Env worker processes stepping several envs each: the same transitions as in-process envs, and
clear errors."""

from __future__ import annotations

import functools

import gymnasium as gym
import numpy as np
import pytest
from conftest import ROOT
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import fireugv  # noqa: F401
from fireugv.collectors import Collectors, split
from fireugv.config import EnvConfig, override
from fireugv.errors import FireUGVError

MAP = str(ROOT / "maps" / "train" / "corridor_a.yaml")


def small_env():
    cfg = override(EnvConfig(), {"max_steps": 6, "mapping": {"pose": "ground_truth"}})
    return gym.make("FireUGV-v0", maps=MAP, config=cfg)


def rollout(envs, steps: int, seed: int = 3):
    """obs, rewards, flags and the info step counter of a fixed action sequence (autoresets
    included: 6-step episodes)."""
    rng = np.random.default_rng(0)
    obs, infos = envs.reset(seed=[seed, seed + 1, seed + 2])
    out = [(obs, None, None, None, infos["step"].copy())]
    for _ in range(steps):
        obs, rew, term, trunc, infos = envs.step(rng.integers(5, size=envs.num_envs))
        out.append((obs, rew, term, trunc, infos["step"].copy()))
    envs.close()
    return out


def test_workers_give_the_transitions_of_in_process_envs():
    make = functools.partial(small_env)
    ref = rollout(SyncVectorEnv([make] * 3, autoreset_mode=AutoresetMode.NEXT_STEP), 14)
    for workers in (1, 2, 3):
        got = rollout(Collectors(make, 3, workers), 14)
        for (o1, r1, te1, tr1, s1), (o2, r2, te2, tr2, s2) in zip(ref, got):
            for k in o1:
                np.testing.assert_array_equal(o1[k], o2[k], err_msg=f"{workers} workers, {k}")
            np.testing.assert_array_equal(s1, s2)
            if r1 is not None:
                np.testing.assert_array_equal(r1, r2)
                np.testing.assert_array_equal(te1 | tr1, te2 | tr2)
    assert any(tr.any() for _, _, _, tr, _ in ref[1:] if tr is not None)  # an autoreset was crossed


def test_returned_observations_are_copies_the_workers_do_not_overwrite():
    envs = Collectors(functools.partial(small_env), 2, 1)
    try:
        obs, _ = envs.reset(seed=[0, 1])
        kept = {k: v.copy() for k, v in obs.items()}
        for _ in range(3):
            envs.step(np.array([0, 1]))
        for k in obs:
            np.testing.assert_array_equal(obs[k], kept[k])
    finally:
        envs.close()


def test_splits_are_contiguous_and_even_and_bad_counts_are_named():
    assert split(5, 2) == [range(0, 3), range(3, 5)]
    assert split(2, 2) == [range(0, 1), range(1, 2)]
    with pytest.raises(FireUGVError, match="1 to 2 worker"):
        split(2, 3)


def test_an_error_in_a_worker_surfaces_with_its_traceback():
    envs = Collectors(functools.partial(small_env), 2, 1)
    try:
        envs.reset(seed=[0, 1])
        with pytest.raises(FireUGVError, match="not a valid Action"):
            envs.step(np.array([9, 9]))
    finally:
        envs.close()


def test_ray_actors_give_the_transitions_of_in_process_envs():
    ray = pytest.importorskip("ray")
    from fireugv.env import FireUGVEnv
    from fireugv.ray_collectors import RayCollectors

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:  # a factory Ray's workers can import (this test module is not on their path)
        cfg = override(EnvConfig(), {"max_steps": 6, "mapping": {"pose": "ground_truth"}})
        make = functools.partial(FireUGVEnv, maps=MAP, config=cfg)
        ref = rollout(SyncVectorEnv([make] * 3, autoreset_mode=AutoresetMode.NEXT_STEP), 8)
        got = rollout(RayCollectors(make, 3, 2), 8)
        for (o1, r1, *_), (o2, r2, *_) in zip(ref, got):
            for k in o1:
                np.testing.assert_array_equal(o1[k], o2[k])
            if r1 is not None:
                np.testing.assert_array_equal(r1, r2)
    finally:
        ray.shutdown()
