"""Exploration and importance-sampling schedules: pure functions of the global env step, so a
resumed run continues them instead of restarting them."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ExponentialSchedule:
    """``start`` decayed geometrically to ``end`` over ``steps``, then held (epsilon 1.0 -> 0.1)."""

    start: float
    end: float
    steps: int

    def __call__(self, step: int) -> float:
        if step >= self.steps:
            return self.end
        return self.start * (self.end / self.start) ** (max(step, 0) / self.steps)


@dataclass(frozen=True)
class LinearSchedule:
    """``start`` moved linearly to ``end`` over ``steps``, then held (PER beta 0.4 -> 1.0)."""

    start: float
    end: float
    steps: int

    def __call__(self, step: int) -> float:
        frac = min(max(step, 0) / max(self.steps, 1), 1.0)
        return self.start + frac * (self.end - self.start)
