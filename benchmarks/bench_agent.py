"""Agent speed: replay costs, learner updates/s per speed option, training env-steps/s, and
Stable-Baselines3's DQN beside ours on the same env and hyperparameters.

    python benchmarks/bench_agent.py [--quick] [--parts replay,learner,profile,train,sb3] [--seed 0]
        [--capacity 50000] [--sample-calls 2000]
        [--updates 20] [--rounds 5] [--learn-updates 40] [--no-compile]
        [--profile-steps 6000] [--profile-learning-starts 1000] [--profile-rounds 2]
        [--train-steps 3500] [--train-learning-starts 500]
        [--sb3-steps 8000] [--sb3-learning-starts 1000] [--eval-per-map 2]
        [--json results/bench_agent.json] [--out results/bench_agent.md]

1. ``replay``: ``PrioritizedReplay`` and ``UniformReplay`` at ``capacity`` (two sub-envs, random
   uint8 64x64 grids in a continuous stream with episode ends): ``add`` per vector step while the
   buffer fills, ``sample(32)`` and ``update_priorities(32)`` on the full buffer (median of every
   call), ``nbytes()``, the RSS and peak-RSS growth of filling it (``/proc/self/status``, each kind
   in a fresh process) and the time of one ``save``.
2. ``learner``: ``DQNLearner.update`` on a batch of 32 for each speed option; the options run
   interleaved over ``rounds`` rounds of ``updates`` updates and report the median round. Each first
   fits a fixed synthetic batch with discount 0 (the target is the reward: a regression) for
   ``learn_updates`` updates from the same initial weights: its final loss beside fp32's shows the
   option still learns. Rows marked * change the learner here only (not a ``LearnerConfig``
   option): ``Adam(fused=False)``, the per-parameter loop; the bf16 learner with its target net in
   float32, which autocast casts at every forward (the learner keeps it in bf16). One
   bf16 update also runs under ``ONEDNN_VERBOSE`` to list the oneDNN kernels (AMX or not).
3. ``profile``: ``configs/main.yaml`` trained for ``profile_steps`` in each of the trainer's
   layouts (``LAYOUTS``: lockstep or the learner thread, one collecting process or one per env),
   interleaved over ``profile_rounds``: steps/s, the env's time per step where it runs, the
   learner's per update, what the loop and each side wait for the other (``train.csv``'s ``*_ms``
   columns, ``fireugv.loop_clock``), and the bound ``max(env, learner / train_freq)`` beside it.
   ``train``: ``fireugv.train.Trainer`` (PER, evaluation off) on maps/train for ``train_steps``
   with one and two env workers: steps/s before and after ``learning_starts`` from ``train.csv``,
   the wall time of ``run()``, and the 300,000-step protocol's minutes extrapolated from them.
4. ``sb3``: Stable-Baselines3's DQN (the optional ``bench`` extra) on the same env through an
   observation wrapper, our network rebuilt as a features extractor and our hyperparameters, beside
   our trainer with uniform replay and with PER, for ``sb3_steps`` env steps each on two workers;
   then every policy (and a random one) on the same maps/val episodes.

Timings on a shared machine are noisy: compare the ratios of rows measured in the same run.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import gymnasium as gym
import numpy as np

import fireugv
from fireugv.config import DQNConfig, LearnerConfig, RunConfig, override
from fireugv.runmeta import git_commit

ROOT = Path(__file__).resolve().parents[1]
PROTOCOL_STEPS, PROTOCOL_LEARNING_STARTS = 300_000, 5_000
# name -> (LearnerConfig fields, torch threads, extra Adam keywords: benchmark-only, marked *)
VARIANTS = {
    "fp32": ({"bf16": False}, 1, {}),
    "bf16 (default)": ({"bf16": True}, 1, {}),
    "channels_last": ({"bf16": False, "channels_last": True}, 1, {}),
    "bf16 + channels_last": ({"bf16": True, "channels_last": True}, 1, {}),
    "compile": ({"bf16": False, "compile": True}, 1, {}),
    "threads 2": ({"bf16": False, "threads": 2}, 2, {}),
    "unfused Adam*": ({"bf16": False}, 1, {"adam": {"fused": False}}),
    "bf16, fp32 target*": ({"bf16": True}, 1, {"target": "float32"}),
}
QUICK = dict(capacity=2_000, sample_calls=50, updates=2, rounds=2, learn_updates=5, compile=False,
             train_steps=120, train_learning_starts=60, train_envs=(1,), sb3_steps=160,
             sb3_learning_starts=80, sb3_envs=1, eval_per_map=1, eval_max_steps=20, profile_steps=200,
             profile_learning_starts=60, profile_rounds=1)  # fmt: skip


# ---------------------------------------------------------------------------------------------
# 1. replay


def _rss_bytes() -> dict:
    """The process's resident and peak resident set sizes (Linux ``/proc/self/status``)."""
    fields = dict(ln.split(":", 1) for ln in open("/proc/self/status") if ln.startswith("Vm"))
    return {k: 1024 * int(fields[k].split()[0]) for k in ("VmRSS", "VmHWM")}


def _reset_peak_rss() -> None:
    """Start the peak (VmHWM) afresh at the current RSS (Linux >= 4.0: clear_refs 5)."""
    with open("/proc/self/clear_refs", "w") as fh:
        fh.write("5")


def replay_costs(kind: str, capacity: int, n_envs: int, sample_calls: int, seed: int) -> dict:
    """Fill one buffer of ``kind`` through ``add`` and time it, then time sampling on it full.

    Run in a fresh process (``run`` does) so the peak-RSS growth is the buffer's alone.
    """
    from fireugv.agent.replay import make_replay

    rng = np.random.default_rng(seed)
    frames = rng.integers(0, 256, (512, 2, 64, 64), dtype=np.uint8)  # the stream cycles these
    vector = rng.normal(0.0, 0.5, (512, 2)).astype(np.float32)  # the default observation's velocity
    _reset_peak_rss()
    rss0 = _rss_bytes()["VmRSS"]
    replay = make_replay(kind, capacity, n_envs, seed=seed, beta_steps=PROTOCOL_STEPS)
    steps = replay.rows + 1  # every row written and the last one's next observation known
    actions, rewards = rng.integers(5, size=(steps, n_envs)), rng.normal(size=(steps, n_envs))
    at = np.arange(n_envs) * 97  # each sub-env's place in the frames
    prev_done, add_s = np.zeros(n_envs, bool), np.empty(steps)
    for k in range(steps):
        i, j = at % len(frames), (at + 1) % len(frames)
        obs, nxt = (frames[i], vector[i]), (frames[j], vector[j])  # as obs_to_arrays gives them
        truncated = (k + 1 + 250 * np.arange(n_envs)) % 500 == 0  # 500-step episodes, staggered
        terminated = np.zeros(n_envs, bool)
        t0 = time.perf_counter()
        replay.add(obs, actions[k], rewards[k], nxt, terminated, truncated, ~prev_done)
        add_s[k] = time.perf_counter() - t0
        prev_done, at = truncated, at + 1
    rss1 = _rss_bytes()
    sample_s, update_s = np.empty(sample_calls), np.empty(sample_calls)
    for c in range(sample_calls):
        t0 = time.perf_counter()
        batch = replay.sample(32, step=c)
        t1 = time.perf_counter()
        replay.update_priorities(batch.indices, rng.exponential(1.0, 32))
        update_s[c] = time.perf_counter() - t1
        sample_s[c] = t1 - t0
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        replay.save(Path(tmp) / "replay.npz")
        save_s = time.perf_counter() - t0
    us = lambda x: float(1e6 * np.median(x))  # noqa: E731
    return {
        "kind": kind, "capacity": replay.capacity, "n_envs": n_envs, "ready": len(replay),
        "add_us": us(add_s), "add_p99_us": float(1e6 * np.quantile(add_s, 0.99)),
        "fill_s": float(add_s.sum()), "sample_us": us(sample_s), "update_priorities_us": us(update_s),
        "nbytes": replay.nbytes(), "rss_growth_bytes": rss1["VmRSS"] - rss0,
        "peak_rss_growth_bytes": rss1["VmHWM"] - rss0, "save_s": save_s,
    }  # fmt: skip


def bench_replay(capacity: int, sample_calls: int, seed: int, n_envs: int = 2) -> dict:
    import multiprocessing as mp

    rows = {}
    for kind in ("per", "uniform"):
        with ProcessPoolExecutor(1, mp_context=mp.get_context("spawn")) as pool:
            rows[kind] = pool.submit(
                replay_costs, kind, capacity, n_envs, sample_calls, seed
            ).result()
    return rows


# ---------------------------------------------------------------------------------------------
# 2. learner


def synthetic_batch(seed: int, batch: int = 32, discount: float = 0.99, grid: int = 64):
    """A ``Batch`` of random grids, vector inputs (velocities), actions and rewards (discount 0: a
    regression)."""
    from fireugv.agent.replay import Batch

    rng = np.random.default_rng(seed)
    g = lambda: rng.integers(0, 256, (batch, 2, grid, grid), dtype=np.uint8)  # noqa: E731
    v = lambda: rng.normal(0.0, 0.5, (batch, 2)).astype(np.float32)  # noqa: E731
    return Batch(grid=g(), vector=v(), action=rng.integers(5, size=batch),
                 reward=rng.normal(size=batch).astype(np.float32), next_grid=g(), next_vector=v(),
                 discount=np.full(batch, discount, np.float32), weights=np.ones(batch, np.float32),
                 indices=np.arange(batch), demo=np.zeros(batch, bool))  # fmt: skip


def _learner(fields: dict, swap: dict, seed: int):
    import torch

    from fireugv.agent.dqn import DQNLearner

    cfg = DQNConfig()
    learner = DQNLearner(cfg, LearnerConfig(**fields), seed=seed)
    if "adam" in swap:  # benchmark-only: the optimiser DQNLearner builds, with extra keywords
        learner.optim = torch.optim.Adam(
            learner.net.parameters(), lr=cfg.lr, eps=cfg.adam_eps, **swap["adam"]
        )
    if "target" in swap:  # benchmark-only: the target net's weights in this dtype
        learner.target.to(getattr(torch, swap["target"]))
    return learner


def _fit(learner, batch, updates: int) -> dict:
    """``updates`` steps on one fixed batch; the first one's time holds torch.compile's."""
    t0 = time.perf_counter()
    losses = [learner.update(batch)["loss"]]
    first_s = time.perf_counter() - t0
    losses += [learner.update(batch)["loss"] for _ in range(updates - 1)]
    return {"first_update_s": first_s, "loss_first": losses[0],
            "loss_last": losses[-1]}  # fmt: skip


def bench_learner(updates: int, rounds: int, learn_updates: int, seed: int, compile: bool = True,
                  variants: dict = VARIANTS) -> dict:  # fmt: skip
    import torch

    threads0 = torch.get_num_threads()
    fit_batch, time_batch = synthetic_batch(seed, discount=0.0), synthetic_batch(seed + 1)
    learners, rows = {}, {}
    for name, (fields, threads, swap) in variants.items():
        if fields.get("compile") and not compile:
            rows[name] = {"skipped": "--no-compile"}
            continue
        torch.set_num_threads(threads)
        try:
            learners[name] = _learner(fields, swap, seed)
            rows[name] = _fit(learners[name], fit_batch, learn_updates)
        except Exception as e:  # torch.compile needs a working C++ toolchain
            learners.pop(name, None)
            rows[name] = {"skipped": f"{type(e).__name__}: {e}".splitlines()[0][:300]}
    rates = {name: [] for name in learners}
    for r in range(rounds):
        order = list(learners)[r % len(learners) :] + list(learners)[: r % len(learners)]
        for name in order:
            torch.set_num_threads(variants[name][1])
            t0 = time.perf_counter()
            for _ in range(updates):
                learners[name].update(time_batch)
            rates[name].append(updates / (time.perf_counter() - t0))
    torch.set_num_threads(threads0)
    return _learner_rows(rows, rates)


def _learner_rows(rows: dict, rates: dict) -> dict:
    base = rows.get("fp32", {})
    fp32_rate = float(np.median(rates["fp32"])) if "fp32" in rates else None
    for name, rate in rates.items():
        row = rows[name]
        row["updates_per_s"] = float(np.median(rate))
        row["ms_per_update"] = 1e3 / row["updates_per_s"]
        row["speedup"] = row["updates_per_s"] / fp32_rate if fp32_rate else float("nan")
        if "loss_last" in base:
            row["loss_vs_fp32"] = row["loss_last"] / base["loss_last"]
            row["learns"] = bool(row["loss_last"] < 0.5 * row["loss_first"]
                                 and row["loss_last"] <= 1.5 * base["loss_last"])  # fmt: skip
    if "compile" in rates and "fp32" in rows:
        rows["compile"]["compile_s"] = rows["compile"]["first_update_s"] - base["first_update_s"]
    return rows


AMX_PROBE = """
import numpy as np, torch
torch.set_num_threads(1)
from fireugv.config import DQNConfig, LearnerConfig
from fireugv.agent.dqn import DQNLearner
from fireugv.agent.replay import Batch
r = np.random.default_rng(0)
g = lambda: r.integers(0, 256, (32, 2, 64, 64), dtype=np.uint8)
z = np.zeros((32, 2), np.float32)
b = Batch(g(), z, np.zeros(32, np.int64), np.zeros(32, np.float32), g(), z, np.ones(32, np.float32),
          np.ones(32, np.float32), np.arange(32), np.zeros(32, bool))
DQNLearner(DQNConfig(), LearnerConfig(bf16={bf16})).update(b)
"""


def onednn_kernels(bf16: bool) -> dict:
    """oneDNN kernels one learner update runs (``ONEDNN_VERBOSE=1`` in a child): name -> count."""
    env = dict(os.environ, ONEDNN_VERBOSE="1")
    out = subprocess.run([sys.executable, "-c", AMX_PROBE.format(bf16=bf16)], env=env,
                         capture_output=True, text=True, timeout=300).stdout  # fmt: skip
    kernels: dict[str, int] = {}
    for line in out.splitlines():
        f = line.split(",")
        if len(f) > 6 and f[2:4] == ["primitive", "exec"]:
            key = f"{f[5]} {f[6]}"  # primitive, implementation
            kernels[key] = kernels.get(key, 0) + 1
    return kernels


def cpu_info() -> dict:
    import torch

    try:
        flags = next(ln for ln in open("/proc/cpuinfo") if ln.startswith("flags")).split()
    except (OSError, StopIteration):
        flags = []
    model = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo")
                  if ln.startswith("model name")), platform.processor()) if flags else platform.processor()  # fmt: skip
    return {"model": model, "cores": os.cpu_count(), "torch": torch.__version__,
            "capability": torch.backends.cpu.get_cpu_capability(),
            "mkldnn": torch.backends.mkldnn.is_available(),
            "flags": [f for f in ("avx512f", "avx512_bf16", "amx_tile", "amx_bf16") if f in flags]}  # fmt: skip


# ---------------------------------------------------------------------------------------------
# 3. training loop


def _run_config(steps: int, learning_starts: int, n_envs: int, replay: str, seed: int) -> RunConfig:
    """The default run shortened to ``steps``: evaluation and replay checkpoints off; epsilon
    reaches its end at the protocol's fraction of the budget (200k of 300k)."""
    eps_steps = max(1, round(steps * DQNConfig().eps_steps / PROTOCOL_STEPS))
    return override(RunConfig(), {
        "dqn": {"eps_steps": eps_steps},
        "replay": {"kind": replay},
        "train": {"steps": steps, "learning_starts": learning_starts, "n_envs": n_envs, "seed": seed,
                  "maps": str(ROOT / "maps" / "train"), "eval_every": 0, "log_every": max(1, learning_starts // 2),
                  "checkpoint_every": 10 * steps, "save_replay": False},
    })  # fmt: skip


def train_speed(
    steps: int, learning_starts: int, n_envs: int, replay: str, seed: int, out: Path
) -> dict:
    """One short ``Trainer`` run; steps/s before and after ``learning_starts`` from train.csv."""
    from fireugv.train import Trainer

    cfg = _run_config(steps, learning_starts, n_envs, replay, seed)
    t0 = time.perf_counter()
    Trainer(cfg, out, progress=False, command="bench_agent").run()
    wall = time.perf_counter() - t0
    with open(out / "train.csv") as fh:
        rows = [
            (int(r["step"]), float(r["steps_per_s"]), int(r["updates"])) for r in csv.DictReader(fh)
        ]
    elapsed = [(s, s / sps, u) for s, sps, u in rows]  # the loop's clock starts at step 0
    warm = [e for e in elapsed if e[0] <= learning_starts] or elapsed[:1]
    s0, t_0, _ = warm[-1]
    s1, t_1, updates = elapsed[-1]
    row = {"n_envs": n_envs, "replay": replay, "steps": s1, "updates": updates, "wall_s": wall,
           "loop_steps_per_s": s1 / t_1, "warmup_steps_per_s": s0 / t_0,
           "learning_steps_per_s": (s1 - s0) / (t_1 - t_0) if s1 > s0 else float("nan")}  # fmt: skip
    row["protocol_minutes"] = (PROTOCOL_LEARNING_STARTS / row["warmup_steps_per_s"] + (
        PROTOCOL_STEPS - PROTOCOL_LEARNING_STARTS) / row["learning_steps_per_s"]) / 60  # fmt: skip
    return row


def bench_train(steps: int, learning_starts: int, envs: tuple, seed: int, tmp: Path) -> list:
    return [train_speed(steps, learning_starts, n, "per", seed, tmp / f"train_{n}") for n in envs]


# ---------------------------------------------------------------------------------------------
# 3b. a training run's profile: the main config, where each side's time goes, and the bound

LAYOUTS = {  # name -> train overrides
    "lockstep, a worker per env": {"overlap": False, "collectors": 2},
    "learner thread, one collector": {"overlap": True, "collectors": 1},
    "learner thread, a worker per env": {"overlap": True, "collectors": 2},
}
"""the trainer's layouts on two envs: updates in the loop between a vector step's start and its
end (lockstep) or in the learner thread (``train.overlap``); the envs in one collecting process or
one process each (``train.collectors``)"""


def profile_run(steps: int, learning_starts: int, layout: dict, seed: int, out: Path,
                overrides: dict | None = None) -> dict:  # fmt: skip
    """A ``Trainer`` run of ``configs/main.yaml`` for ``steps`` with ``layout``'s train fields
    (evaluation and replay checkpoints off) and any other config ``overrides`` (nested, as
    ``fireugv.config.override`` takes them); the per-step parts from its train.csv windows after
    the first learning one (the worlds of the maps are built in the first episodes)."""
    from fireugv.config import override
    from fireugv.train import Trainer, load_run_config

    log_every = max(100, (steps - learning_starts) // 8)
    cfg = load_run_config(ROOT / "configs" / "main.yaml", {"train": {
        "steps": steps, "learning_starts": learning_starts, "seed": seed, "maps": str(ROOT / "maps" / "train"),
        "eval_every": 0, "log_every": log_every, "checkpoint_every": 10 * steps, "save_replay": False,
        **layout}})  # fmt: skip
    cfg = override(cfg, overrides or {}, "overrides")
    t0 = time.perf_counter()
    Trainer(cfg, out, progress=False, command="bench_agent profile").run()
    wall = time.perf_counter() - t0
    with open(out / "train.csv") as fh:
        logged = list(csv.DictReader(fh))
    rows = [r for r in logged if int(r["step"]) > learning_starts + log_every] or logged[-1:]
    mean = lambda k: float(np.mean([float(r[k]) for r in rows]))  # noqa: E731
    sps = len(rows) / sum(1.0 / float(r["steps_per_s"]) for r in rows)  # equal windows: harmonic
    wall_ms, env_ms, t = 1e3 / sps, mean("env_ms"), cfg.train
    from fireugv.train import collector_count

    collectors = max(1, collector_count(cfg))
    learn_ms = mean("learn_ms")  # per env step, wherever the learner runs
    per_update = mean("learn_ms_per_update")
    bound_ms = max(env_ms, per_update / t.train_freq)
    return {"layout": layout, "collectors": collectors, "overlap": t.overlap, "steps": int(rows[-1]["step"]),
            "windows": len(rows), "wall_s": wall, "steps_per_s": sps, "env_ms": env_ms,
            "learn_ms_per_update": per_update, "learn_ms": learn_ms,
            "act_add_ms": mean("act_ms") + mean("add_ms"), "loop_wait_ms": mean("wait_ms") + mean("lag_ms"),
            "collector_wait_ms": max(0.0, wall_ms - env_ms / collectors),
            "learner_wait_ms": max(0.0, wall_ms - learn_ms) if t.overlap else float("nan"),
            "bound_steps_per_s": 1e3 / bound_ms, "vs_bound": (1e3 / bound_ms) / sps,
            "cpu_busy": mean("cpu_busy"),
            "protocol_minutes": PROTOCOL_STEPS / sps / 60}  # fmt: skip


def bench_profile(steps: int, learning_starts: int, rounds: int, seed: int, tmp: Path) -> dict:
    """Every layout ``rounds`` times, interleaved (a noisy machine drifts); the median run of each."""
    runs = {name: [] for name in LAYOUTS}
    for k in range(rounds):
        for name, layout in LAYOUTS.items():
            folder = tmp / f"profile_{k}_{list(LAYOUTS).index(name)}"
            runs[name].append(profile_run(steps, learning_starts, layout, seed, folder))
    out = {}
    for name, rs in runs.items():
        best = sorted(rs, key=lambda r: r["steps_per_s"])[len(rs) // 2]
        out[name] = best | {"rounds_steps_per_s": [r["steps_per_s"] for r in rs]}
    return out


# ---------------------------------------------------------------------------------------------
# 4. Stable-Baselines3 side by side


class GridVelocityObs(gym.ObservationWrapper):
    """FireUGV-v0's Dict observation as SB3 wants an image and a vector: ``grid`` uint8
    (2, S, S) (occupancy, heat: SB3 scales image spaces by 1/255, as our network does) and
    ``velocity`` float32 (2,) as it is."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        n = env.observation_space["occupancy"].shape[0]
        self.observation_space = gym.spaces.Dict({
            "grid": gym.spaces.Box(0, 255, (2, n, n), np.uint8),
            "velocity": env.observation_space["velocity"],
        })  # fmt: skip

    def observation(self, obs: dict) -> dict:
        return {"grid": np.stack([obs["occupancy"], obs["heat"]]), "velocity": obs["velocity"]}


def make_sb3_env(maps: str, max_steps: int | None = None) -> gym.Env:
    import fireugv  # noqa: F401  (registers FireUGV-v0 in a fresh worker)
    from fireugv.config import EnvConfig, TrainConfig

    # the env of our training runs: the training camera period (``train.camera_period``)
    cfg = EnvConfig(camera_period=TrainConfig().camera_period)
    cfg = cfg if max_steps is None else dataclasses.replace(cfg, max_steps=max_steps)
    return GridVelocityObs(gym.make("FireUGV-v0", maps=maps, config=cfg))


def _import_sb3():
    try:
        import stable_baselines3
    except ImportError as e:
        raise ImportError(
            "the SB3 comparison needs Stable-Baselines3: pip install 'fireugv[bench]'"
        ) from e
    return stable_baselines3


def sb3_extractor():
    """Our ``QNetwork`` trunk as an SB3 features extractor: conv 32 8x8/4, conv 64 4x4/2, flatten,
    concat velocity, fc 512 + ReLU. With ``net_arch=[]`` SB3's Q head is one linear layer, like ours."""
    import torch
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

    from fireugv.agent.networks import QNetwork

    class FireUGVExtractor(BaseFeaturesExtractor):
        def __init__(self, observation_space, hidden: int = 512):
            super().__init__(observation_space, features_dim=hidden)
            twin = QNetwork(5, observation_space["grid"].shape[-1], hidden)
            self.conv, self.fc = twin.conv, twin.fc

        def forward(self, obs: dict) -> torch.Tensor:
            x = self.conv(obs["grid"])  # already float and / 255 (SB3's preprocess_obs)
            return self.fc(torch.cat([x, obs["velocity"].to(x.dtype)], dim=1))

    return FireUGVExtractor


def sb3_speed(steps: int, learning_starts: int, n_envs: int, seed: int, out: Path) -> dict:
    """SB3's DQN with our run's hyperparameters for ``steps`` env steps; the model saved in ``out``."""
    sb3 = _import_sb3()
    import torch
    from stable_baselines3 import DQN
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    torch.set_num_threads(LearnerConfig().threads)
    d, c = DQNConfig(), _run_config(steps, learning_starts, n_envs, "uniform", seed)
    t0 = time.perf_counter()
    vec = make_vec_env(make_sb3_env, n_envs, seed=seed * 1000, env_kwargs={"maps": c.train.maps},
                       vec_env_cls=SubprocVecEnv if n_envs > 1 else DummyVecEnv,
                       vec_env_kwargs={"start_method": "spawn"} if n_envs > 1 else None)  # fmt: skip
    model = DQN(
        "MultiInputPolicy", vec, learning_rate=d.lr, buffer_size=c.replay.capacity,
        learning_starts=learning_starts, batch_size=d.batch_size, gamma=d.gamma, tau=1.0,
        # train_freq counts vector steps: one gradient step per train_freq env steps, like ours
        train_freq=max(1, c.train.train_freq // n_envs), gradient_steps=1,
        target_update_interval=d.target_update,  # env steps (SB3 divides by n_envs itself)
        exploration_fraction=c.dqn.eps_steps / steps, exploration_initial_eps=d.eps_start,
        exploration_final_eps=d.eps_end, max_grad_norm=d.grad_clip,
        optimize_memory_usage=False,  # DictReplayBuffer does not support it
        policy_kwargs={"features_extractor_class": sb3_extractor(), "net_arch": [],
                       "features_extractor_kwargs": {"hidden": d.hidden},
                       "optimizer_kwargs": {"eps": d.adam_eps}},
        seed=seed, device="cpu", verbose=0,
    )  # fmt: skip
    t1 = time.perf_counter()
    model.learn(total_timesteps=steps)
    t2 = time.perf_counter()
    model.save(out / "sb3_dqn.zip")
    buf = model.replay_buffer  # obs and next_obs both stored: Dict spaces rule out the shared one
    arrays = [*buf.observations.values(), *buf.next_observations.values(), buf.actions,
              buf.rewards, buf.dones, buf.timeouts]  # fmt: skip
    vec.close()
    return {"n_envs": n_envs, "replay": "uniform (SB3 DictReplayBuffer)", "steps": model.num_timesteps,
            "updates": model._n_updates, "wall_s": time.perf_counter() - t0, "setup_s": t1 - t0,
            "loop_steps_per_s": model.num_timesteps / (t2 - t1), "sb3": sb3.__version__,
            "buffer_size": buf.buffer_size * buf.n_envs,
            "replay_nbytes": int(sum(a.nbytes for a in arrays)), "path": str(out / "sb3_dqn.zip")}  # fmt: skip


class SB3Policy:
    """An SB3 model as a fireugv policy: ``act(obs, belief)`` on FireUGV-v0's own observation."""

    name = "sb3"

    def __init__(self, path: str | Path):
        from stable_baselines3 import DQN

        self.model = DQN.load(path, device="cpu")

    def reset(self) -> None:
        pass

    def act(self, obs: dict, belief=None) -> int:
        grid = np.stack([obs["occupancy"], obs["heat"]])
        action, _ = self.model.predict(
            {"grid": grid, "velocity": obs["velocity"]}, deterministic=True
        )
        return int(action)


def _policy(kind: str, path: str | None, seed: int):
    if kind == "sb3":
        return SB3Policy(path)
    if kind == "fireugv":
        from fireugv.agent.policy import DQNPolicy

        return DQNPolicy(path, seed=seed)
    from fireugv.agent.random_policy import RandomPolicy

    return RandomPolicy(seed)


def eval_episode(job: dict) -> dict:
    """One greedy episode of ``job``'s policy on map ``job['map']`` with seed ``job['seed']``."""
    import torch

    import fireugv  # noqa: F401
    from fireugv.config import EnvConfig

    torch.set_num_threads(1)
    env = gym.make("FireUGV-v0", maps=job["maps"], config=EnvConfig(max_steps=job["max_steps"]))
    policy = _policy(job["kind"], job["path"], job["seed"])
    obs, info = env.reset(seed=job["seed"], options={"map": job["map"]})
    ret, terminated, truncated = 0.0, False, False
    while not (terminated or truncated):
        obs, r, terminated, truncated, info = env.step(policy.act(obs, None))
        ret += float(r)
    env.close()
    return {"name": job["name"], "map": job["map"], "seed": job["seed"], "return": ret,
            "nav_success": bool(info["reached_fire"]), "ext_success": bool(terminated),
            "collisions": int(info["collisions"]), "steps": int(info["step"])}  # fmt: skip


def evaluate_side_by_side(
    policies: dict, per_map: int, max_steps: int, seed: int = 100_000
) -> dict:
    """Every policy (name -> (kind, path)) on the same maps/val episodes, two worker processes."""
    import multiprocessing as mp

    from fireugv.env import map_paths
    from fireugv.sim.mapfile import load_map

    maps = str(ROOT / "maps" / "val")
    names = [load_map(p).name for p in map_paths(maps)]
    jobs = [{"name": n, "kind": k, "path": p, "maps": maps, "map": m, "seed": seed + i,
             "max_steps": max_steps} for n, (k, p) in policies.items()
            for i, m in enumerate(m for m in names for _ in range(per_map))]  # fmt: skip
    with ProcessPoolExecutor(2, mp_context=mp.get_context("spawn")) as pool:
        episodes = list(pool.map(eval_episode, jobs))
    out = {}
    for n in policies:
        eps = [e for e in episodes if e["name"] == n]
        out[n] = {"episodes": len(eps), **{k: float(np.mean([e[k] for e in eps])) for k in
                  ("nav_success", "ext_success", "return", "collisions", "steps")}}  # fmt: skip
    return out


def bench_sb3(steps: int, learning_starts: int, n_envs: int, per_map: int, max_steps: int,
              seed: int, tmp: Path) -> dict:  # fmt: skip
    try:
        _import_sb3()
    except ImportError as e:
        return {"skipped": str(e)}
    runs = {f"fireugv {k}": train_speed(steps, learning_starts, n_envs, k, seed, tmp / f"sb3_vs_{k}")
            for k in ("uniform", "per")}  # fmt: skip
    (tmp / "sb3").mkdir()
    runs["SB3 DQN"] = sb3_speed(steps, learning_starts, n_envs, seed, tmp / "sb3")
    policies = {name: ("fireugv", str(tmp / f"sb3_vs_{k}" / "checkpoints" / "last.pt"))
                for name, k in (("fireugv uniform", "uniform"), ("fireugv per", "per"))}  # fmt: skip
    policies["SB3 DQN"] = ("sb3", runs["SB3 DQN"]["path"])
    policies["random"] = ("random", None)
    return {"runs": runs, "eval": evaluate_side_by_side(policies, per_map, max_steps)}


# ---------------------------------------------------------------------------------------------


def run(parts: tuple = ("replay", "learner", "profile", "train", "sb3"), seed: int = 0, capacity: int = 50_000,
        sample_calls: int = 2_000, updates: int = 20, rounds: int = 5, learn_updates: int = 40,
        compile: bool = True, train_steps: int = 3_500, train_learning_starts: int = 500,
        train_envs: tuple = (1, 2), sb3_steps: int = 8_000, sb3_learning_starts: int = 1_000,
        sb3_envs: int = 2, eval_per_map: int = 2, eval_max_steps: int = 500, profile_steps: int = 6_000,
        profile_learning_starts: int = 1_000, profile_rounds: int = 2) -> dict:  # fmt: skip
    """Run the benchmark ``parts``; returns their numbers and the settings."""
    settings = {k: v for k, v in locals().items()}
    res = {"settings": settings, "fireugv": fireugv.__version__, "commit": git_commit(), "cpu": cpu_info(),
           "seconds": {}}  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp, _environ(TORCHINDUCTOR_CACHE_DIR=f"{tmp}/inductor"):
        jobs = {  # a fresh inductor cache: torch.compile's time is a cold start's
            "replay": lambda: bench_replay(capacity, sample_calls, seed),
            "learner": lambda: {"variants": bench_learner(updates, rounds, learn_updates, seed, compile),
                                "onednn_bf16": onednn_kernels(True), "onednn_fp32": onednn_kernels(False)},
            "profile": lambda: bench_profile(profile_steps, profile_learning_starts, profile_rounds, seed,
                                             Path(tmp)),
            "train": lambda: bench_train(train_steps, train_learning_starts, tuple(train_envs), seed, Path(tmp)),
            "sb3": lambda: bench_sb3(sb3_steps, sb3_learning_starts, sb3_envs, eval_per_map, eval_max_steps,
                                     seed, Path(tmp)),
        }  # fmt: skip
        for part in parts:
            t0 = time.perf_counter()
            res[part] = jobs[part]()
            res["seconds"][part] = time.perf_counter() - t0
    return res


@contextlib.contextmanager
def _environ(**values: str):
    """Environment variables set for the block, restored after it."""
    saved = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _mib(n: float) -> str:
    return f"{n / 2**20:.0f} MiB"


def _table_replay(rows: dict) -> list[str]:
    lines = ["## Replay (two sub-envs, 64x64 grids)", "",
             "| replay | capacity | add µs / vector step | add p99 µs | fill s | sample(32) µs | "
             "update_priorities(32) µs | nbytes() | RSS growth | peak RSS growth | save s |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for r in rows.values():
        lines.append(f"| {r['kind']} | {r['capacity']} | {r['add_us']:.0f} | {r['add_p99_us']:.0f} | "
                     f"{r['fill_s']:.1f} | {r['sample_us']:.0f} | {r['update_priorities_us']:.0f} | "
                     f"{_mib(r['nbytes'])} | {_mib(r['rss_growth_bytes'])} | {_mib(r['peak_rss_growth_bytes'])} | {r['save_s']:.1f} |")  # fmt: skip
    return lines


def _table_learner(res: dict, cpu: dict) -> list[str]:
    s = res["settings"]
    lines = ["## Learner (`DQNLearner.update`, batch 32)", "",
             f"{s['rounds']} interleaved rounds of {s['updates']} updates, median round; learns: loss "
             f"after {s['learn_updates']} updates on a fixed regression batch (discount 0) under half "
             "its first and within 1.5x fp32's. * = changed by the benchmark only: `Adam(fused=False)` (the "
             "per-parameter loop); the bf16 learner's target net in float32, cast at every forward (the "
             "learner keeps it in bf16).",
             "", "| option | updates/s | ms / update | vs fp32 | first loss | loss after fit | vs fp32 | learns |",
             "|---|---:|---:|---:|---:|---:|---:|---|"]  # fmt: skip
    for name, r in res["learner"]["variants"].items():
        if "skipped" in r:
            lines.append(f"| {name} | skipped: {r['skipped']} | | | | | | |")
            continue
        extra = f" (compile {r['compile_s']:.0f} s)" if "compile_s" in r else ""
        lines.append(f"| {name}{extra} | {r['updates_per_s']:.1f} | {r['ms_per_update']:.1f} | "
                     f"{r['speedup']:.2f}x | {r['loss_first']:.3f} | {r['loss_last']:.4f} | "
                     f"{r.get('loss_vs_fp32', float('nan')):.2f} | {'yes' if r.get('learns') else 'no'} |")  # fmt: skip
    amx = {k: v for k, v in res["learner"]["onednn_bf16"].items() if "amx" in k}
    lines += ["", f"CPU: {cpu['model']}, {cpu['cores']} cores, flags {', '.join(cpu['flags']) or 'none'}; "
              f"torch {cpu['torch']} ({cpu['capability']}, oneDNN {'on' if cpu['mkldnn'] else 'off'}). "
              f"oneDNN kernels of one bf16 update: {_kernels(res['learner']['onednn_bf16']) or 'none (no oneDNN bf16 kernel on this CPU)'} "
              f"({'AMX used' if amx else 'no AMX kernel'}); of one fp32 update: "
              f"{_kernels(res['learner']['onednn_fp32']) or 'none (fp32 convolutions and matmuls are not oneDNN primitives here)'}"]  # fmt: skip
    return lines


def _kernels(k: dict) -> str:
    return ", ".join(
        f"{n} x{c}" for n, c in sorted(k.items(), key=lambda x: -x[1]) if "reorder" not in n
    )


def _table_runs(runs: dict) -> list[str]:
    lines = ["| run | workers | replay | env steps | updates | loop steps/s | warm-up steps/s | "
             "learning steps/s | wall s | 300k protocol min |", "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for name, r in runs.items():
        nan = float("nan")
        lines.append(f"| {name} | {r['n_envs']} | {r['replay']} | {r['steps']} | {r['updates']} | "
                     f"{r['loop_steps_per_s']:.1f} | {r.get('warmup_steps_per_s', nan):.1f} | "
                     f"{r.get('learning_steps_per_s', nan):.1f} | {r['wall_s']:.0f} | "
                     f"{r.get('protocol_minutes', nan):.0f} |")  # fmt: skip
    return lines


def _table_profile(res: dict) -> list[str]:
    s = res["settings"]
    lines = ["## A training run, profiled (`configs/main.yaml`)", "",
             f"{s['profile_steps']} env steps per run, learning_starts {s['profile_learning_starts']}, each "
             f"layout {s['profile_rounds']} times interleaved (the median run shown; every run's steps/s in the "
             "last column); the parts from train.csv's windows after the first learning one. Per env step [ms]: "
             "the env where it runs (its worker, the A* demonstrator included), the learner (per update, and per "
             "env step wherever it runs), the loop's own acting and storing, and what each side waits for the "
             "other. Bound: `max(env, learner / train_freq)`, the env on one core and the learner on the other. "
             "CPU busy: the machine's cores in use over those windows (`/proc/stat`, whoever ran on them).",
             "", "| layout | collectors | steps/s | env ms | learner ms / update | learner ms | act + add ms | "
             "loop waits ms | a collector waits ms | learner waits ms | bound steps/s | bound / steps/s | CPU busy | "
             "300k min | every run steps/s |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]  # fmt: skip
    for name, r in res["profile"].items():
        runs = ", ".join(f"{x:.0f}" for x in r["rounds_steps_per_s"])
        lines.append(f"| {name} | {r['collectors']} | {r['steps_per_s']:.1f} | {r['env_ms']:.2f} | "
                     f"{r['learn_ms_per_update']:.1f} | {r['learn_ms']:.2f} | {r['act_add_ms']:.2f} | "
                     f"{r['loop_wait_ms']:.2f} | {r['collector_wait_ms']:.2f} | {r['learner_wait_ms']:.2f} | "
                     f"{r['bound_steps_per_s']:.0f} | {r['vs_bound']:.2f}x | {100 * r['cpu_busy']:.0f} % | "
                     f"{r['protocol_minutes']:.0f} | {runs} |")  # fmt: skip
    return lines


def _table_sb3(res: dict) -> list[str]:
    s, r = res["settings"], res["sb3"]
    if "skipped" in r:
        return ["## Stable-Baselines3 side by side", "", f"skipped: {r['skipped']}"]
    sb3 = r["runs"]["SB3 DQN"]
    lines = ["## Stable-Baselines3 side by side", "",
             f"{s['sb3_steps']} env steps each on {s['sb3_envs']} workers, learning_starts "
             f"{s['sb3_learning_starts']}, SB3 {sb3['sb3']} (`{'SubprocVecEnv' if s['sb3_envs'] > 1 else 'DummyVecEnv'}`, `DictReplayBuffer`: "
             f"no `optimize_memory_usage` for Dict observations, so it stores next observations too: "
             f"{_mib(sb3['replay_nbytes'])} allocated for {sb3['buffer_size']} transitions). Same network, lr, buffer, batch, "
             "gamma, target interval, train frequency, Huber loss, grad clip; epsilon 1 -> 0.1 over the "
             "first 2/3 of the steps, exponentially for ours and linearly (all SB3 offers) for SB3, which also "
             "explores all its envs together per vector step. SB3's loop time excludes its setup "
             f"({sb3['setup_s']:.0f} s); ours from train.csv excludes the env workers' start.", ""]  # fmt: skip
    lines += _table_runs(r["runs"])
    lines += ["", f"Greedy evaluation on maps/val ({s['eval_per_map']} episodes per map, the same seeds "
              f"for every policy, {s['eval_max_steps']}-step limit):", "",
              "| policy | episodes | navigation success | extinguishing success | return | collisions | steps |",
              "|---|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for name, e in r["eval"].items():
        lines.append(f"| {name} | {e['episodes']} | {100 * e['nav_success']:.0f} % | "
                     f"{100 * e['ext_success']:.0f} % | {e['return']:.1f} | {e['collisions']:.1f} | {e['steps']:.0f} |")  # fmt: skip
    return lines


def table(res: dict) -> str:
    lines = [f"fireugv {res['fireugv']} ({res['commit']}), {res['cpu']['model']}, {res['cpu']['cores']} "
             "cores shared with other jobs: compare rows of one run, not runs. Seconds per part: "
             + ", ".join(f"{k} {v:.0f}" for k, v in res["seconds"].items()), ""]  # fmt: skip
    if "replay" in res:
        lines += _table_replay(res["replay"]) + [""]
    if "learner" in res:
        lines += _table_learner(res, res["cpu"]) + [""]
    if "profile" in res:
        lines += _table_profile(res) + [""]
    if "train" in res:
        s = res["settings"]
        lines += ["## Training loop (`Trainer`, PER, evaluation off)", "",
                  f"{s['train_steps']} env steps, learning_starts {s['train_learning_starts']}, train_freq 4, "
                  "the config's learner (bf16 where the CPU has it) on 1 thread; the protocol's minutes extrapolate 5,000 warm-up and 295,000 "
                  "learning steps from the rates here (periodic evaluation and checkpoints not included).", ""]  # fmt: skip
        lines += _table_runs({f"fireugv per, {r['n_envs']} worker(s)": r for r in res["train"]}) + [
            ""
        ]
    if "sb3" in res:
        lines += _table_sb3(res) + [""]
    full = ROOT / "results" / "train_300k" / "time.txt"  # ``experiments/train_300k.py``'s run
    if full.is_file():
        wall = [x.split(": ", 1)[1] for x in full.read_text().splitlines() if "Elapsed" in x]
        lines += ["## A full run", "",
                  f"A 300k-step run of `configs/main.yaml` took {wall[0] if wall else '?'} (h:mm:ss or m:ss) from "
                  "`fireugv train` to its final checkpoint, 12 periodic evaluations included "
                  "(`results/train_300k/`).", ""]  # fmt: skip
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="tiny sizes (the smoke test's)")
    ap.add_argument(
        "--parts", default="replay,learner,profile,train,sb3", help="comma-separated parts to run"
    )
    ap.add_argument("--seed", type=int, default=0)
    for name, default in (("capacity", 50_000), ("sample-calls", 2_000), ("updates", 20), ("rounds", 5),
                          ("learn-updates", 40), ("train-steps", 3_500), ("train-learning-starts", 500),
                          ("sb3-steps", 8_000), ("sb3-learning-starts", 1_000), ("sb3-envs", 2),
                          ("eval-per-map", 2), ("eval-max-steps", 500), ("profile-steps", 6_000),
                          ("profile-learning-starts", 1_000), ("profile-rounds", 2)):  # fmt: skip
        ap.add_argument(
            f"--{name}",
            type=int,
            default=None,
            help=f"default {default} ({QUICK.get(name.replace('-', '_'), default)} with --quick)",
        )
    ap.add_argument(
        "--train-envs", default=None, help="comma-separated worker counts (default 1,2)"
    )
    ap.add_argument("--no-compile", action="store_true", help="skip the torch.compile variant")
    ap.add_argument("--json", type=Path, help="also write the numbers here")
    ap.add_argument("--out", type=Path, help="also write the Markdown tables here")
    args = ap.parse_args(argv)
    kwargs = dict(QUICK) if args.quick else {}
    for key, value in vars(args).items():
        if key in ("quick", "parts", "json", "out", "no_compile", "seed") or value is None:
            continue
        kwargs[key] = tuple(int(x) for x in value.split(",")) if key == "train_envs" else value
    if args.no_compile:
        kwargs["compile"] = False
    res = run(parts=tuple(p for p in args.parts.split(",") if p), seed=args.seed, **kwargs)
    text = table(res)
    print(text)
    for path, body in (
        (args.json, json.dumps(res, indent=2, default=str)),
        (args.out, text + "\n"),
    ):
        if path:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(body)


if __name__ == "__main__":
    main()
