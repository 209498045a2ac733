"""Env worker processes that each step several envs, observations handed over in shared memory.

``Collectors(make_env, n_envs, n_workers)`` is a Gymnasium ``VectorEnv`` (next-step autoreset, as the
trainer's ``AsyncVectorEnv`` was): the ``n_envs`` envs are split over ``n_workers`` spawned processes,
each stepping its envs one after the other. On a machine with few cores that is the layout the
trainer wants, one collecting process per core the learner leaves free (``TrainConfig.collectors``):
an env worker per env puts more processes than cores on the machine, and the learner's updates then
share their core with an env.

A worker writes its envs' observations into one shared-memory array per observation key (no
pickling of grids); rewards, flags and infos come back over its pipe. ``step_wait`` returns copies,
so the observations it returned stay as they were while the workers step on. The envs, their seeds
and the actions decide everything: the same seeds and actions give the same transitions whatever the
number of workers (``tests/test_collectors.py``).
"""

from __future__ import annotations

import multiprocessing as mp
import traceback
from collections.abc import Callable

import numpy as np
from gymnasium import spaces
from gymnasium.vector import VectorEnv
from gymnasium.vector.utils import batch_space

from .errors import FireUGVError


def split(n_envs: int, n_workers: int) -> list[range]:
    """The envs of each worker: ``n_envs`` split into ``n_workers`` contiguous, near-equal ranges."""
    if not 1 <= n_workers <= n_envs:
        raise FireUGVError(f"collectors: expected 1 to {n_envs} worker processes, got {n_workers}")
    base, extra = divmod(n_envs, n_workers)
    out, start = [], 0
    for w in range(n_workers):
        size = base + (w < extra)
        out.append(range(start, start + size))
        start += size
    return out


class SplitVectorEnv(VectorEnv):
    """A vector env whose steps are sent (``step_async``) and then gathered (``step_wait``)."""

    def _spaces(self, make_env: Callable, n_envs: int) -> None:
        """Spaces and metadata of ``n_envs`` envs from ``make_env``, from one built here and closed
        (a check too that the env builds)."""
        probe = make_env()
        self.num_envs = n_envs
        self.single_observation_space = probe.observation_space
        self.single_action_space = probe.action_space
        self.metadata = dict(probe.metadata, autoreset_mode="NextStep")
        probe.close()
        self.observation_space = batch_space(self.single_observation_space, n_envs)
        self.action_space = batch_space(self.single_action_space, n_envs)

    def step(self, actions):
        self.step_async(actions)
        return self.step_wait()


class Collectors(SplitVectorEnv):
    """``n_envs`` envs from ``make_env`` (a picklable callable) in ``n_workers`` processes."""

    def __init__(self, make_env: Callable, n_envs: int, n_workers: int):
        self.ranges = split(n_envs, n_workers)
        self._spaces(make_env, n_envs)
        if not isinstance(self.single_observation_space, spaces.Dict) or not all(
            isinstance(s, spaces.Box) for s in self.single_observation_space.spaces.values()
        ):
            raise FireUGVError("Collectors: expected a Dict observation space of Box spaces")
        ctx = mp.get_context("spawn")
        self._shared = {}  # key -> (raw shared buffer, shape, dtype) of the batched observation
        for key, box in self.single_observation_space.spaces.items():
            shape, dtype = (n_envs, *box.shape), np.dtype(box.dtype)
            raw = ctx.RawArray("b", int(np.prod(shape)) * dtype.itemsize)
            self._shared[key] = (raw, shape, dtype)
        self._obs = {k: np.frombuffer(raw, dtype=dt).reshape(shape)
                     for k, (raw, shape, dt) in self._shared.items()}  # fmt: skip
        self._pipes, self._procs = [], []
        for r in self.ranges:
            parent, child = ctx.Pipe()
            p = ctx.Process(target=_work, args=(child, make_env, r, self._shared), daemon=True,
                            name=f"fireugv-collector-{r.start}")  # fmt: skip
            p.start()
            child.close()
            self._pipes.append(parent)
            self._procs.append(p)
        self._waiting = False
        self.closed = False

    # ------------------------------------------------------------------ the VectorEnv interface
    def reset(self, *, seed=None, options=None):
        seeds = _seeds(seed, self.num_envs)
        for pipe, r in zip(self._pipes, self.ranges):
            pipe.send(("reset", ([seeds[i] for i in r], options)))
        infos = {}
        for pipe, r in zip(self._pipes, self.ranges):
            for i, info in zip(r, self._receive(pipe)):
                infos = self._add_info(infos, info, i)
        return self._copy(), infos

    def step_async(self, actions) -> None:
        actions = np.asarray(actions)
        for pipe, r in zip(self._pipes, self.ranges):
            pipe.send(("step", actions[r.start : r.stop]))
        self._waiting = True

    def step_wait(self):
        outs = [self._receive(pipe) for pipe in self._pipes]
        self._waiting = False
        return (self._copy(), *gather(self, self.ranges, outs))

    def close(self, terminate: bool = False, **kwargs) -> None:
        if self.closed:
            return
        self.closed = True
        for pipe, p in zip(self._pipes, self._procs):
            if terminate or self._waiting:
                p.terminate()
            else:
                try:
                    pipe.send(("close", None))
                except (BrokenPipeError, OSError):
                    p.terminate()
        for pipe, p in zip(self._pipes, self._procs):
            p.join(timeout=10)
            if p.is_alive():
                p.kill()
            pipe.close()

    # ------------------------------------------------------------------ pieces
    def _copy(self) -> dict:
        return {k: v.copy() for k, v in self._obs.items()}

    def _receive(self, pipe):
        try:
            kind, data = pipe.recv()
        except (EOFError, ConnectionResetError) as e:
            raise FireUGVError("an env worker process died (see its output above)") from e
        if kind == "error":
            raise FireUGVError(f"an env worker failed:\n{data}")
        return data


def gather(venv: VectorEnv, ranges: list[range], outs: list[list[tuple]]):
    """(rewards, terminated, truncated, infos) of a vector step from each group's
    ``EnvGroup.step`` tuples, the infos in Gymnasium's vector form."""
    n = venv.num_envs
    rewards, terms, truncs = np.zeros(n, dtype=np.float64), np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    infos = {}
    for r, out in zip(ranges, outs):
        for i, (rew, te, tr, info) in zip(r, out):
            rewards[i], terms[i], truncs[i] = rew, te, tr
            infos = venv._add_info(infos, info, i)
    return rewards, terms, truncs, infos


def _seeds(seed, n: int) -> list:
    if seed is None:
        return [None] * n
    if isinstance(seed, int):
        return [seed + i for i in range(n)]
    if len(seed) != n:
        raise FireUGVError(f"reset: expected {n} seeds, got {len(seed)}")
    return list(seed)


class EnvGroup:
    """A worker's envs, stepped in turn with next-step autoreset (the step after an episode's end
    resets that env, the action ignored, reward 0): what a ``Collectors`` process or a
    ``RayCollectors`` actor holds."""

    def __init__(self, make_env: Callable, n: int):
        self.envs = [make_env() for _ in range(n)]
        self.needs_reset = [False] * n

    def reset(self, seeds: list, options=None) -> tuple[list[dict], list[dict]]:
        """Each env reset with its seed: (observations, infos)."""
        obs, infos = [], []
        for j, (env, s) in enumerate(zip(self.envs, seeds)):
            o, info = env.reset(seed=s, options=options)
            self.needs_reset[j] = False
            obs.append(o)
            infos.append(info)
        return obs, infos

    def step(self, actions) -> tuple[list[dict], list[tuple]]:
        """Each env stepped (or reset): (observations, (reward, terminated, truncated, info) each)."""
        obs, out = [], []
        for j, (env, a) in enumerate(zip(self.envs, actions)):
            if self.needs_reset[j]:
                o, info = env.reset()
                rew, te, tr = 0.0, False, False
            else:
                o, rew, te, tr, info = env.step(a)
            self.needs_reset[j] = bool(te or tr)
            obs.append(o)
            out.append((float(rew), bool(te), bool(tr), info))
        return obs, out

    def close(self) -> None:
        for env in self.envs:
            env.close()


def _work(pipe, make_env: Callable, envs_range: range, shared: dict) -> None:
    """A worker: its envs (``EnvGroup``); observations into the shared arrays' rows."""
    obs_out = {k: np.frombuffer(raw, dtype=dt).reshape(shape) for k, (raw, shape, dt) in shared.items()}
    rows, group = list(envs_range), None

    def put(obs: list[dict]) -> None:
        for row, o in zip(rows, obs):
            for k, v in o.items():
                obs_out[k][row] = v

    try:
        group = EnvGroup(make_env, len(rows))
        while True:
            cmd, data = pipe.recv()
            if cmd == "reset":
                obs, infos = group.reset(*data)
                put(obs)
                pipe.send(("ok", infos))
            elif cmd == "step":
                obs, out = group.step(data)
                put(obs)
                pipe.send(("ok", out))
            elif cmd == "close":
                break
    except (KeyboardInterrupt, EOFError, BrokenPipeError):
        pass
    except Exception:
        try:
            pipe.send(("error", traceback.format_exc()))
        except (BrokenPipeError, OSError):
            pass
    finally:
        if group is not None:
            group.close()
        pipe.close()
