"""The training envs as Ray actors: ``fireugv train --executor ray --actors N [--address ADDR]``.

``RayCollectors(make_env, n_envs, n_actors, address)`` is the same Gymnasium ``VectorEnv`` as
``fireugv.collectors.Collectors`` (next-step autoreset, the envs split into contiguous groups), with
each group held by a Ray actor (one CPU each) on the cluster at ``address`` instead of a local
process: ``step_async`` sends every actor its actions, ``step_wait`` gathers their observations
from Ray's object store. The trainer around it is the local one, unchanged: its replay, learner
(thread), checkpoints, resume and logs; the same seeds and actions give the same transitions as the
local workers.

Acting stays in the trainer, so each vector step is one round trip to every actor: this scales
collection to the cores of a cluster while a step's env time outweighs a round trip (a few ms on a
LAN), not to Ape-X's hundreds of actors acting on their own network copies.

A cluster: start Ray on the head (``ray start --head``) and each node (``ray start --address
HEAD:6379``), with fireugv installed on every node at the same version and the maps at the same
path; then ``fireugv train --executor ray --actors N --address HEAD:6379`` on the head.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .collectors import EnvGroup, SplitVectorEnv, _seeds, gather, split
from .errors import FireUGVError


class _EnvActor:
    """A Ray actor's envs (``EnvGroup``); observations returned stacked per key."""

    def __init__(self, make_env: Callable, n: int):
        self.group = EnvGroup(make_env, n)

    def reset(self, seeds: list, options=None):
        obs, infos = self.group.reset(seeds, options)
        return _stack(obs), infos

    def step(self, actions):
        obs, out = self.group.step(actions)
        return _stack(obs), out

    def close(self) -> None:
        self.group.close()


def _stack(obs: list[dict]) -> dict:
    return {k: np.stack([o[k] for o in obs]) for k in obs[0]}


class RayCollectors(SplitVectorEnv):
    """``n_envs`` envs from ``make_env`` in ``n_actors`` Ray actors (``address``: a running cluster;
    None: the ``ray.init`` already made in this process, or a new local one)."""

    def __init__(self, make_env: Callable, n_envs: int, n_actors: int, address: str | None = None):
        from .executors import _import_ray

        ray = self.ray = _import_ray()
        if not ray.is_initialized():
            ray.init(address=address or None, include_dashboard=False, log_to_driver=False)
        self.ranges = split(n_envs, n_actors)
        self._spaces(make_env, n_envs)
        actor = ray.remote(num_cpus=1)(_EnvActor)
        self._actors = [actor.remote(make_env, len(r)) for r in self.ranges]
        self._refs = None
        self.closed = False

    def reset(self, *, seed=None, options=None):
        seeds = _seeds(seed, self.num_envs)
        refs = [a.reset.remote([seeds[i] for i in r], options) for a, r in zip(self._actors, self.ranges)]
        parts = self._get(refs)
        infos = {}
        for (_, group_infos), r in zip(parts, self.ranges):
            for i, info in zip(r, group_infos):
                infos = self._add_info(infos, info, i)
        return self._concat([p[0] for p in parts]), infos

    def step_async(self, actions) -> None:
        actions = np.asarray(actions)
        self._refs = [a.step.remote(actions[r.start : r.stop]) for a, r in zip(self._actors, self.ranges)]

    def step_wait(self):
        parts, self._refs = self._get(self._refs), None
        return (self._concat([p[0] for p in parts]), *gather(self, self.ranges, [p[1] for p in parts]))

    def close(self, terminate: bool = False, **kwargs) -> None:
        if self.closed:
            return
        self.closed = True
        for a in self._actors:
            if not terminate and self._refs is None:
                try:
                    self.ray.get(a.close.remote(), timeout=30)
                except Exception:  # noqa: BLE001 - killed below either way
                    pass
            self.ray.kill(a)

    def _get(self, refs):
        try:
            return self.ray.get(refs)
        except self.ray.exceptions.RayActorError as e:
            raise FireUGVError(f"a Ray env actor died: {e}") from e
        except self.ray.exceptions.RayTaskError as e:
            raise FireUGVError(f"a Ray env actor failed:\n{e}") from e

    @staticmethod
    def _concat(parts: list[dict]) -> dict:
        return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
