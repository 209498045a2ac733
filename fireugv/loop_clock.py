"""Where a training loop's time goes: the env side (inside the workers) and the main process's parts.

``StepClock`` wraps an env and reports the seconds its ``step`` took in ``info["env_s"]``, measured
inside the process that steps it (a worker), demonstrations' expert included. ``LoopClock``
sums the main process's seconds per part (``with clock("learn"): ...``) and counts the env steps
and updates they covered; ``row()`` turns a stretch into the per-step columns of ``train.csv``
and ``reset()`` starts the next stretch. ``cpu_busy`` is the machine's CPU use over the stretch
(all its cores, whoever ran on them; ``/proc/stat``, NaN where there is none): how much of the
machine the loop leaves idle.
"""

from __future__ import annotations

import math
import time
from collections import defaultdict
from contextlib import contextmanager

import gymnasium as gym

PARTS = ("act", "learn", "wait", "add", "lag")
"""the trainer's parts: choosing actions, gradient updates (sampling and priorities included; in
the learner thread when ``train.overlap``), blocked waiting for the env workers, storing
transitions, blocked waiting for the learner thread to catch up"""


def cpu_times(path: str = "/proc/stat") -> tuple[float, float] | None:
    """(busy, total) time of all the machine's cores since boot [clock ticks], from the first line
    of Linux's ``/proc/stat`` (user nice system idle iowait irq softirq steal ...); None where that
    file cannot be read."""
    try:
        with open(path) as fh:
            ticks = [float(x) for x in fh.readline().split()[1:9]]
    except (OSError, ValueError):
        return None
    if len(ticks) < 5:
        return None
    total = sum(ticks)
    return total - ticks[3] - ticks[4], total


def busy_fraction(start: tuple[float, float] | None, end: tuple[float, float] | None) -> float:
    """The fraction of the machine's CPU time that was busy between two ``cpu_times`` (NaN without
    both, or with no ticks between them)."""
    if start is None or end is None or end[1] <= start[1]:
        return math.nan
    return (end[0] - start[0]) / (end[1] - start[1])


class StepClock(gym.Wrapper):
    """``info["env_s"]``: [s] wall time of this ``step`` (or ``reset``) where the env runs."""

    def reset(self, **kwargs):
        t0 = time.perf_counter()
        obs, info = self.env.reset(**kwargs)
        return obs, {**info, "env_s": time.perf_counter() - t0}

    def step(self, action):
        t0 = time.perf_counter()
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, {**info, "env_s": time.perf_counter() - t0}


class LoopClock:
    """Seconds per main-process part, env-side seconds, env steps and updates of one stretch."""

    def __init__(self):
        self.reset()

    def reset(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.env_s = 0.0
        self.steps = 0
        self.updates = 0
        self.t0 = time.perf_counter()
        self.cpu0 = cpu_times()

    @contextmanager
    def __call__(self, part: str):
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.seconds[part] += time.perf_counter() - t0

    def row(self) -> dict[str, float]:
        """The stretch per env step [ms]: the env side (``env_ms``: one env's step where it runs,
        summed over the envs), each main part, the learner per update (``learn_ms_per_update``);
        and the machine's CPU busy fraction (``cpu_busy``)."""
        n = max(self.steps, 1)
        out = {"env_ms": 1e3 * self.env_s / n}
        out |= {f"{p}_ms": 1e3 * self.seconds[p] / n for p in PARTS}
        out["learn_ms_per_update"] = 1e3 * self.seconds["learn"] / max(self.updates, 1)
        out["cpu_busy"] = busy_fraction(self.cpu0, cpu_times())
        return out
