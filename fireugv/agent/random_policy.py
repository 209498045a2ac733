"""The random policy: the floor any learned policy must clear."""

from __future__ import annotations

import numpy as np

from ..types import Belief


class RandomPolicy:
    """Uniform random actions from its own seeded generator."""

    name = "random"

    def __init__(self, seed: int = 0):
        self.rng = np.random.default_rng(seed)

    def reset(self) -> None:
        pass

    def act(self, obs, belief: Belief) -> int:
        return int(self.rng.integers(5))
