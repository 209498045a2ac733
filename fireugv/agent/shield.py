"""A forward shield: FORWARD is not allowed while the ego crop shows an obstacle in its path.

The robot's swept path, from ``start`` ahead of its centre (by default just outside its body) to
``ahead`` metres beyond its body, ``half_width`` either side of its centre line, is read from the
occupancy crop of the observation (``fireugv.observation``: robot at the centre facing the top; the
grid channel ``"occupancy"``, found by its place in ``observation.channels``). A
cell at or above ``occupied_u8`` (the log-odds grid's uint8: 128 = even odds) in that window blocks
FORWARD; the agent then picks among the other four actions, greedy or at random (a preemptive shield,
Alshiekh et al. 2018). The mask depends on the observation alone, so the learner applies the same one
to the next state of a replayed transition (its target's max ranges over allowed actions only) and a
trained policy needs nothing but its observation.

``NoShield`` is the degenerate case (``dqn.shield`` off): every action allowed, FORWARD never
blocked, random actions uniform over all of them, so acting and the learner have one code path.
"""

from __future__ import annotations

import numpy as np

from ..config import DQNConfig, ObservationConfig
from ..errors import ConfigError
from ..types import Action

BODY = 0.26  # [m] just outside the robot's body (radius 0.25), where A*'s front check starts


class ForwardShield:
    """``allowed(grid)``: bool [B, 5] of the actions allowed in each observation of the batch;
    ``channel`` is the occupancy crop's index among the grid channels."""

    def __init__(self, size: int, cell: float, ahead: float = 0.45, half_width: float = 0.27,
                 start: float = BODY, occupied_u8: int = 140, n_actions: int = 5,
                 channel: int = 0):  # fmt: skip
        centres = (size / 2 - np.arange(size) - 0.5) * cell  # ahead (rows) = left (cols) offsets
        tol = cell / 2  # a cell whose square reaches into the path counts
        reach = BODY + ahead  # the path's far end does not move with ``start``
        rows = np.flatnonzero((centres >= start - tol) & (centres <= reach + tol))
        cols = np.flatnonzero(np.abs(centres) <= half_width + tol)
        self.rows, self.cols = slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1)
        self.occupied_u8, self.n_actions, self.channel = occupied_u8, n_actions, channel

    def forward_blocked(self, occupancy: np.ndarray) -> np.ndarray:
        """bool [B]: an occupied cell lies in the path ahead, for occupancy crops uint8 [B, G, G]."""
        window = occupancy[:, self.rows, self.cols]
        return (window >= self.occupied_u8).any(axis=(1, 2))

    def allowed(self, grid: np.ndarray) -> np.ndarray:
        """bool [B, |A|] for observation grids uint8 [B, C, G, G] (occupancy: ``channel``)."""
        mask = np.ones((len(grid), self.n_actions), dtype=bool)
        mask[:, int(Action.FORWARD)] = ~self.forward_blocked(grid[:, self.channel])
        return mask

    @staticmethod
    def random_actions(allowed: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """int64 [B]: one allowed action per row, uniformly at random."""
        u = rng.random(allowed.shape) * allowed  # disallowed actions score 0 and never win
        return u.argmax(axis=1).astype(np.int64)


class NoShield:
    """No shield: ``allowed(grid)`` is True for every action of every observation."""

    def __init__(self, n_actions: int = 5):
        self.n_actions = n_actions

    def forward_blocked(self, occupancy: np.ndarray) -> np.ndarray:
        """bool [B]: all False, for occupancy crops uint8 [B, G, G]."""
        return np.zeros(len(occupancy), dtype=bool)

    def allowed(self, grid: np.ndarray) -> np.ndarray:
        """bool [B, |A|], all True, for observation grids uint8 [B, C, G, G]."""
        return np.ones((len(grid), self.n_actions), dtype=bool)

    @staticmethod
    def random_actions(allowed: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """int64 [B]: one action per row of ``allowed`` (bool [B, |A|]), uniformly among all
        ``|A|`` (one ``rng.integers`` draw per row)."""
        return rng.integers(allowed.shape[1], size=len(allowed))


def shield_for(
    cfg: DQNConfig, obs: ObservationConfig, n_actions: int = 5
) -> ForwardShield | NoShield:
    """The shield of a ``DQNConfig``: a ``ForwardShield`` over the occupancy channel of the ego
    crops ``obs`` describes when ``cfg.shield`` is on, else ``NoShield``. A shield over an
    observation without an occupancy channel is a ``ConfigError``."""
    if not cfg.shield:
        return NoShield(n_actions)
    if "occupancy" not in obs.channels:
        raise ConfigError(
            "dqn.shield: the forward shield reads the occupancy crop, but "
            f"env.observation.channels {list(obs.channels)} has no 'occupancy'"
        )
    return ForwardShield(obs.size, obs.cell, cfg.shield_ahead, cfg.shield_half_width,
                         cfg.shield_start, cfg.shield_occupied_u8, n_actions,
                         obs.channels.index("occupancy"))  # fmt: skip
