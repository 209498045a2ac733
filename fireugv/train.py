"""``fireugv train``: DQN (+PER) on FireUGV-v0, collecting in worker processes while the learner trains.

One loop, read in one sitting (after CleanRL's ``dqn_atari.py``)::

    actions = epsilon-greedy(Q(obs))                  # epsilon: 1.0 -> 0.1 exponentially; obs: the
                                                      # grid channels and vector inputs the run's
                                                      # env.observation names (obs_to_arrays)
    envs.step_async(actions)                          # the env workers step ...
    learner thread: the gradient steps now due        # ... while the learner trains (or, with
                    (replay.sample, learner.update)   #     train.overlap false, the loop runs them
                                                      #     here, in lockstep)
    next_obs, ... = envs.step_wait()
    replay.add(real transitions only)                 # Gymnasium 1.x next-step autoreset: the step
                                                      # after an episode end is the reset, not a move
    every target_update steps: copy the target net; every eval_every: evaluate on maps/val;
    every checkpoint_every: atomic checkpoint (model, optimizer, replay, schedules, RNG states)

The envs run in ``train.collectors`` worker processes (``fireugv.collectors``, observations in
shared memory), at ``train.camera_period`` (the training envs only). The learner thread
(``fireugv.learner_thread``) keeps one update per ``train_freq`` env steps, at most four behind the
loop, and is drained before every checkpoint and evaluation. ``train.csv`` says where each window's
time went (``fireugv.loop_clock``: the env in its worker, acting, learning, storing, waiting).

The run folder holds ``config.yaml`` (the resolved config), ``meta.json`` (package version, git
commit, command), ``train.csv``, ``eval.csv``, ``checkpoints/last.pt`` (+ ``replay_<step>.npz``),
``best.pt`` (best periodic evaluation by extinguishing, then navigation success, then return; a policy file for ``fireugv evaluate --policy``) and
``learning_curve.png``. ``resume=True`` continues a killed run from ``last.pt``: the same step, the
same epsilon/beta schedules, the same replay contents and RNG states; the rows its logs got after
``last.pt`` are dropped, since the resumed run logs those steps again.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import sys
import time
from collections import deque
from pathlib import Path

import numpy as np

from .checkpoint import (
    NO_SCORE,
    kept_best,
    policy_dict,
    read_checkpoint,
    resumed_config,
    score,
    write_checkpoint,
)
from .config import EnvConfig, RunConfig, to_dict
from .errors import ConfigError, FireUGVError
from .runmeta import atomic_save, run_meta
from .trainlog import CsvLog, drop_rows_after


def training_env(cfg: RunConfig, n: int):
    """One of the run's ``n`` training envs: FireUGV-v0 on ``train.maps`` with the training env
    config, the A* demonstrator's share of the episodes (``train.demo_fraction``) and the step
    clock (``info["env_s"]``). Module level, so that env worker processes can build it."""
    import gymnasium as gym

    import fireugv  # noqa: F401

    from .loop_clock import StepClock

    t = cfg.train
    env = gym.make("FireUGV-v0", maps=t.maps, config=training_env_config(cfg))
    if t.demo_fraction > 0:  # each env's share of the run's demonstration window
        from .agent.demo import ExpertDemos

        env = ExpertDemos(env, t.demo_fraction, -(-t.demo_until // n) if t.demo_until else 0,
                          expert=cfg.heuristic)  # fmt: skip
    return StepClock(env)


def usable_cores() -> int:
    """CPU cores this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def collector_count(cfg: RunConfig) -> int:
    """Env worker processes of a run (``train.collectors``; 0 there: one per env, at most one per
    core); 0 here means the envs step in the main process (a single env, auto)."""
    t = cfg.train
    if t.collectors:
        return min(t.collectors, t.n_envs)
    if t.n_envs == 1:
        return 0
    return max(1, min(t.n_envs, usable_cores()))


def make_envs(cfg: RunConfig, n: int):
    """``n`` training envs as one vector env (next-step autoreset): Ray actors (``train.executor:
    ray``), or ``collector_count(cfg)`` worker processes (``fireugv.collectors``), in-process for
    0."""
    import functools

    from gymnasium.vector import AutoresetMode, SyncVectorEnv

    from .collectors import Collectors

    make = functools.partial(training_env, cfg, n)
    t = cfg.train
    if t.executor == "ray":
        from .ray_collectors import RayCollectors

        return RayCollectors(make, n, min(t.actors or n, n), t.ray_address or None)
    w = collector_count(cfg)
    if w == 0:
        return SyncVectorEnv([make] * n, autoreset_mode=AutoresetMode.NEXT_STEP)
    return Collectors(make, n, w)


def training_env_config(cfg: RunConfig) -> EnvConfig:
    """The env of the training episodes: ``cfg.env`` with the training camera period
    (``train.camera_period``) and the curriculum's near-fire spawns (``train.spawn_near_fire``);
    evaluation and checkpoints keep ``cfg.env`` itself."""
    t, r = cfg.train, dataclasses.replace
    env = r(cfg.env, camera_period=t.camera_period) if t.camera_period else cfg.env
    if t.spawn_near_fire == 0:
        return env
    fire = r(
        env.sim.fire,
        spawn_near_fire=t.spawn_near_fire,
        spawn_near_distance=t.spawn_near_distance,
    )
    return r(env, sim=r(env.sim, fire=fire))


class Trainer:
    """One training run in ``out``; ``run()`` trains to ``cfg.train.steps`` and returns a summary."""

    def __init__(self, cfg: RunConfig, out: str | Path, resume: bool = False,
                 progress: bool = True, command: str | None = None):  # fmt: skip
        self.out, self.progress = Path(out), progress
        self.ckpt_dir = self.out / "checkpoints"
        last = self.ckpt_dir / "last.pt"
        self.resume_from = None
        if last.exists():
            if not resume:
                raise FireUGVError(
                    f"{self.out}: holds a run already (checkpoints/last.pt); pass --resume to "
                    "continue it or choose another --out"
                )
            self.resume_from = last
            cfg = resumed_config(cfg, last)
        elif resume and self.out.exists() and any(self.out.iterdir()):
            raise FireUGVError(f"{self.out}: --resume given but there is no checkpoints/last.pt")
        if cfg.replay.beta_steps == 0:
            cfg = dataclasses.replace(
                cfg, replay=dataclasses.replace(cfg.replay, beta_steps=cfg.train.steps)
            )
        self.cfg = cfg
        self._validate(cfg)
        self.command = command or " ".join(sys.argv)

    # ------------------------------------------------------------------ setup
    @staticmethod
    def _validate(cfg: RunConfig) -> None:
        t, d = cfg.train, cfg.dqn
        if t.executor not in ("local", "ray"):
            raise ConfigError(f"train.executor: expected local or ray, got {t.executor!r}")
        if t.executor == "local" and (t.actors or t.ray_address):
            raise ConfigError("train.actors / train.ray_address: only with train.executor ray")
        if cfg.replay.kind not in ("per", "uniform"):
            raise ConfigError(f"replay.kind: expected per or uniform, got {cfg.replay.kind!r}")
        for name, v in (("train.steps", t.steps), ("train.n_envs", t.n_envs),
                        ("train.train_freq", t.train_freq), ("dqn.batch_size", d.batch_size),
                        ("dqn.n_step", d.n_step), ("dqn.target_update", d.target_update),
                        ("replay.capacity", cfg.replay.capacity)):  # fmt: skip
            if v < 1:
                raise ConfigError(f"{name}: expected a positive integer, got {v}")
        if not 0 < d.eps_end <= d.eps_start <= 1:
            raise ConfigError(f"dqn.eps_start/eps_end: expected 0 < end <= start <= 1, got "
                              f"{d.eps_start} -> {d.eps_end}")  # fmt: skip

    def _build(self) -> None:
        import torch

        from .agent.dqn import DQNLearner
        from .agent.replay import make_replay
        from .agent.schedules import ExponentialSchedule

        c, o = self.cfg, self.cfg.env.observation
        torch.set_num_threads(max(1, c.learner.threads))
        self.learner = DQNLearner(c.dqn, c.learner, obs_cfg=o, seed=c.train.seed)
        r = c.replay
        self.replay = make_replay(r.kind, r.capacity, n_envs=c.train.n_envs, alpha=r.alpha,
                                  beta0=r.beta0, beta1=r.beta1, beta_steps=r.beta_steps, eps=r.eps,
                                  n_step=c.dqn.n_step, gamma=c.dqn.gamma, seed=c.train.seed + 1,
                                  grid_size=o.size, channels=len(o.channels), vector=o.vector_size)  # fmt: skip
        self.epsilon = ExponentialSchedule(c.dqn.eps_start, c.dqn.eps_end, c.dqn.eps_steps)
        self.rng = np.random.default_rng(c.train.seed + 2)
        self.step, self.episodes, self.best, self.restarts = 0, 0, NO_SCORE, 0
        self.demo_episodes = 0  # of ``episodes``: driven by the A* baseline (train.demo_fraction)
        self.recent = deque(maxlen=20)  # last episodes: (return, all out, reached, length)

    def _write_run_files(self) -> None:
        import yaml

        self.out.mkdir(parents=True, exist_ok=True)
        self.ckpt_dir.mkdir(exist_ok=True)
        (self.out / "config.yaml").write_text(yaml.safe_dump(to_dict(self.cfg), sort_keys=False))
        meta = run_meta(self.command, self.resume_from)
        (self.out / "meta.json").write_text(json.dumps(meta, indent=2))

    # ------------------------------------------------------------------ checkpoints
    def _policy_dict(self) -> dict:
        return policy_dict(self.learner.net.state_dict(), self.cfg, self.step)

    def save_checkpoint(self) -> Path:
        """``checkpoints/last.pt`` (``fireugv.checkpoint.write_checkpoint``): the policy, the
        learner and the loop's state, beside the replay it names."""
        state = {"learner": self.learner.state_dict(), "episodes": self.episodes,
                 "demo_episodes": self.demo_episodes, "restarts": self.restarts,
                 "recent": [list(x) for x in self.recent], "rng": self.rng.bit_generator.state}  # fmt: skip
        return write_checkpoint(self.ckpt_dir, self._policy_dict(), state, self.replay,
                                self.cfg.train.save_replay)  # fmt: skip

    def _load_checkpoint(self, path: Path) -> None:
        ck = read_checkpoint(path, self.replay)
        self.learner.load_state_dict(ck["learner"])
        self.step, self.episodes = int(ck["step"]), int(ck["episodes"])
        self.restarts = int(ck["restarts"]) + 1
        self.demo_episodes = int(ck.get("demo_episodes", 0))
        self.recent.extend(tuple(x) for x in ck["recent"])
        self.rng.bit_generator.state = ck["rng"]

    # ------------------------------------------------------------------ the loop
    def run(self) -> dict:
        from tqdm import tqdm

        from .agent.dqn import obs_to_arrays
        from .loop_clock import LoopClock

        self._build()
        if self.resume_from:
            self._load_checkpoint(self.resume_from)
            for log in ("train.csv", "eval.csv"):  # the killed stretch is logged again
                drop_rows_after(self.out / log, self.step)
            self.best = kept_best(self.out)
        self._write_run_files()
        c, t, o = self.cfg, self.cfg.train, self.cfg.env.observation
        envs = make_envs(c, t.n_envs)
        # a resumed run starts fresh episodes from seeds of its own (restarts), not the first ones
        obs, infos = envs.reset(
            seed=[t.seed * 1000 + self.restarts * t.n_envs + i for i in range(t.n_envs)]
        )
        obs = obs_to_arrays(obs, o)  # (grid [n_envs, C, S, S], vector [n_envs, V]): what is stored
        prev_done = np.zeros(t.n_envs, bool)
        ep_ret = np.zeros(t.n_envs)
        logs = CsvLog(self.out / "train.csv", resume=self.resume_from is not None)
        bar = tqdm(total=t.steps, initial=self.step, unit="step", desc="train", disable=not self.progress,
                   dynamic_ncols=True, mininterval=0.5 if sys.stderr.isatty() else 30)  # fmt: skip
        due, stats, t0, s0 = 0.0, [], time.perf_counter(), self.step  # t0, s0: the rate's window
        clock = LoopClock()  # where the window's time went (train.csv's *_ms columns)
        bg = None  # the learner thread (``train.overlap``), else updates run in the loop
        if t.overlap:
            from .learner_thread import LearnerThread

            bg = LearnerThread(self.learner, self.replay, c.dqn.batch_size)
        marks = {k: self.step // v if v else 0 for k, v in (("log", t.log_every), ("eval", t.eval_every),
                 ("ckpt", t.checkpoint_every), ("target", c.dqn.target_update))}  # fmt: skip
        try:
            while self.step < t.steps:
                with clock("act"):
                    grid, vec = obs
                    eps = self.epsilon(self.step)
                    if self.step < t.learning_starts:
                        actions = self.learner.random_actions(grid, self.rng)
                    else:
                        actions = self.learner.act(grid, vec, eps, self.rng,
                                                   net=bg.actor if bg else None)  # fmt: skip
                demo = None
                if "expert_action" in infos:  # demonstration episodes: the A* baseline drives
                    demo = infos["expert_action"] >= 0
                    actions = np.where(demo, infos["expert_action"], actions)
                pending = _step_async(envs, actions)
                if bg is not None:  # the thread trains while the loop collects
                    clock.seconds["lag"] += bg.submit(int(due), self.step)
                else:
                    with clock("learn"):
                        for _ in range(int(due)):  # the learner trains while the workers step
                            batch = self.replay.sample(c.dqn.batch_size, self.step)
                            info = self.learner.update(batch)
                            self.replay.update_priorities(batch.indices, info["td_abs"])
                            stats.append((info["loss"], info["q"]))
                clock.updates += int(due)
                due -= int(due)
                with clock("wait"):
                    next_obs, rew, term, trunc, infos = _step_wait(envs, pending)
                if not np.all(np.isfinite(rew)):
                    raise FloatingPointError(
                        f"env returned a non-finite reward {rew} at step {self.step}"
                    )
                valid = ~prev_done
                with clock("add"):
                    next_obs = obs_to_arrays(next_obs, o)
                    with bg.lock if bg else contextlib.nullcontext():
                        self.replay.add(obs, actions, rew, next_obs, term, trunc, valid, demo)
                n = int(valid.sum())
                clock.steps += n
                clock.env_s += float(np.sum(infos["env_s"][valid])) if "env_s" in infos else 0.0
                self.step += n
                bar.update(n)
                if self.step >= t.learning_starts and len(self.replay) >= c.dqn.batch_size:
                    due += n / t.train_freq
                ep_ret += np.where(valid, rew, 0.0)
                done = (term | trunc) & valid
                for i in np.flatnonzero(done):
                    self.episodes += 1
                    if "demo" in infos and infos["demo"][i]:
                        self.demo_episodes += 1
                        ep_ret[i] = 0.0
                        continue  # the training statistics are the agent's own episodes
                    self.recent.append((float(ep_ret[i]), bool(term[i]), bool(infos["reached_fire"][i]),
                                        int(infos["step"][i])))  # fmt: skip
                    ep_ret[i] = 0.0
                prev_done, obs = term | trunc, next_obs
                if self._crossed(marks, "target", c.dqn.target_update):
                    if bg is not None:
                        bg.sync_target()  # after the updates queued before this step
                    else:
                        self.learner.sync_target()
                if self._crossed(marks, "log", t.log_every):
                    if bg is not None:
                        stats += bg.take_stats()
                        clock.seconds["learn"] = bg.take_busy_s()
                    row = self._log_row(eps, stats, (self.step - s0) / (time.perf_counter() - t0))
                    logs.write(row | clock.row())
                    stats, t0, s0 = [], time.perf_counter(), self.step
                    clock.reset()
                    bar.set_postfix(sps=f"{row['steps_per_s']:.0f}", ret=f"{row['ep_return']:.1f}",
                                    ext=f"{row['ext_rate']:.2f}", eps=f"{eps:.2f}")  # fmt: skip
                if t.eval_every and self._crossed(marks, "eval", t.eval_every):
                    if bg is not None:
                        bg.drain()
                    self.periodic_eval()
                    t0, s0 = time.perf_counter(), self.step  # steps/s counts training only
                    clock.reset()
                if self._crossed(marks, "ckpt", t.checkpoint_every):
                    if bg is not None:
                        bg.drain()
                    self.save_checkpoint()
                    t0, s0 = time.perf_counter(), self.step
                    clock.reset()
            if bg is not None:
                bg.drain()
        except BaseException:
            envs.close(terminate=True)  # a worker may hold a pending step: do not wait for it
            raise
        else:
            envs.close()
        finally:
            if bg is not None:
                bg.close()
            bar.close()
            logs.close()
        self.save_checkpoint()
        if t.eval_every and not (self.out / "eval.csv").exists():
            self.periodic_eval()
        self.plot()
        return {
            "step": self.step,
            "episodes": self.episodes,
            "best": self.best,
            "out": str(self.out),
        }

    def periodic_eval(self) -> dict:
        """Evaluate the current greedy policy on ``eval_maps``; keep ``best.pt`` by success."""
        from .evaluate import evaluate

        t = self.cfg.train
        policy = self.ckpt_dir / "policy.pt"
        atomic_save(self._policy_dict(), policy)
        res = evaluate([str(policy)], t.eval_maps, t.eval_episodes, seed=100_000,
                       out=self.out / "eval" / f"step_{self.step:09d}", workers=min(2, t.eval_episodes),
                       config=self.cfg.env, progress=False)  # fmt: skip
        r = res[str(policy)]
        row = {"step": self.step, "nav_success": r["nav_success"], "ext_success": r["ext_success"],
               "tte_with_failures_s": r["tte_with_failures_mean"], "collisions_per_episode": r["collisions_per_episode"],
               "return": r["return_mean"]}  # fmt: skip
        log = CsvLog(self.out / "eval.csv", resume=True)
        log.write(row)
        log.close()
        if score(row) > self.best:
            self.best = score(row)
            atomic_save(self._policy_dict() | {"eval": row}, self.out / "best.pt")
        return row

    def plot(self) -> None:
        from .report import learning_curve

        learning_curve(self.out)

    # ------------------------------------------------------------------ pieces
    def _crossed(self, marks: dict, key: str, every: int) -> bool:
        k = self.step // every
        if k > marks[key]:
            marks[key] = k
            return True
        return False

    def _log_row(self, eps: float, stats: list, sps: float) -> dict:
        rec = list(self.recent)
        mean = lambda i: float(np.mean([x[i] for x in rec])) if rec else float("nan")  # noqa: E731
        demos = {"demo_episodes": self.demo_episodes} if self.cfg.train.demo_fraction else {}
        return {"step": self.step, "episodes": self.episodes, "ep_return": mean(0), "ext_rate": mean(1),
                "nav_rate": mean(2), "ep_length": mean(3),
                "loss": float(np.mean([s[0] for s in stats])) if stats else float("nan"),
                "q_mean": float(np.mean([s[1] for s in stats])) if stats else float("nan"),
                "epsilon": eps, "beta": self.replay.beta(self.step), "updates": self.learner.updates,
                "steps_per_s": sps} | demos  # fmt: skip


def _step_async(envs, actions):
    """Start a vector step; returns what ``_step_wait`` needs (in-process envs step there)."""
    if hasattr(envs, "step_async"):
        envs.step_async(actions)
        return None
    return actions


def _step_wait(envs, pending):
    return envs.step(pending) if pending is not None else envs.step_wait()


def load_run_config(path: str | Path | None, overrides: dict | None = None) -> RunConfig:
    """``configs/*.yaml`` (fields of ``RunConfig``) applied to the defaults, then ``overrides``."""
    from .config import load_config, override

    cfg = load_config(path, RunConfig()) if path else RunConfig()
    return override(cfg, overrides or {}, "overrides")


__all__ = ["Trainer", "load_run_config"]
