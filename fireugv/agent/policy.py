"""A trained DQN as a policy: ``DQNPolicy(path).act(obs, belief)``, and the checkpoint file format.

A policy file (``best.pt``, ``policy.pt``, and ``last.pt`` which adds the learner's state) is a
``torch.save`` dict with ``format`` (``FORMAT``), ``net`` (the Q-network's state dict), ``config`` (the
run's resolved config as plain dicts), ``step``, ``version`` and ``commit``. The network's shape
comes from the config's ``dqn`` and ``env.observation`` (its channels and vector inputs; a file
written before those fields existed has the paper's two channels and the velocity).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from ..config import DQNConfig, ObservationConfig, RunConfig, from_dict
from ..errors import ConfigError, FireUGVError
from .dqn import obs_to_arrays
from .networks import QNetwork, q_network
from .shield import shield_for

FORMAT = "fireugv-dqn-1"


def load_checkpoint(path: str | Path) -> dict:
    """The checkpoint dict at ``path``, checked: a clear ``FireUGVError`` names what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise FireUGVError(f"{path}: checkpoint not found")
    try:
        ck = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # a truncated or foreign file
        raise FireUGVError(
            f"{path}: not a readable torch checkpoint ({type(e).__name__}: {e})"
        ) from e
    if not isinstance(ck, dict) or ck.get("format") != FORMAT:
        raise FireUGVError(f"{path}: not a fireugv DQN checkpoint (expected format {FORMAT!r})")
    try:
        ck["run_config"] = from_dict(RunConfig, ck["config"])
    except ConfigError as e:
        raise FireUGVError(f"{path}: its config does not fit this version of fireugv: {e}") from e
    return ck


def build_network(
    cfg: DQNConfig, obs: ObservationConfig, state: dict | None = None, where: str = ""
) -> QNetwork:
    """The Q-network of ``cfg`` over the observation ``obs`` describes; loading ``state`` into it,
    with a clear error on a mismatch."""
    net = q_network(cfg, obs)
    if state is not None:
        try:
            net.load_state_dict(state)
        except RuntimeError as e:
            raise FireUGVError(
                f"{where}: the weights do not fit the network of its config "
                f"(hidden={cfg.hidden}, dueling={cfg.dueling}, grid={obs.size}, "
                f"channels={list(obs.channels)}, vector={list(obs.vector)}): {e}"
            ) from e
    return net


class DQNPolicy:
    """Greedy (or ``epsilon``-greedy) actions of a trained Q-network from the observation alone
    (among those its forward shield allows, when its config has one)."""

    name = "dqn"

    def __init__(self, path: str | Path, epsilon: float | None = None, seed: int = 0):
        ck = load_checkpoint(path)
        self.path, self.config = Path(path), ck["run_config"]
        self.obs_cfg = self.config.env.observation
        self.net = build_network(self.config.dqn, self.obs_cfg, ck["net"], str(path))
        self.net.eval()
        self.epsilon = self.config.dqn.eval_epsilon if epsilon is None else epsilon
        self.rng = np.random.default_rng(seed)
        self.shield = shield_for(self.config.dqn, self.obs_cfg)

    def reset(self) -> None:
        pass

    def act(self, obs: dict, belief=None) -> int:
        grid, vector = obs_to_arrays(obs, self.obs_cfg)
        if not np.all(np.isfinite(vector)):
            raise FireUGVError(
                f"DQNPolicy: the observation's vector inputs {list(self.obs_cfg.vector)} hold NaN or inf"
            )
        if self.rng.random() < self.epsilon:
            return int(self.shield.random_actions(self.shield.allowed(grid), self.rng)[0])
        return int(self.greedy(grid, vector)[0])

    def greedy(self, grid: np.ndarray, vector: np.ndarray) -> np.ndarray:
        """Greedy actions [B] for a batch (``obs_to_arrays``: uint8 grids [B, C, G, G], vector
        inputs [B, V] float32), among those the shield allows."""
        with torch.no_grad():
            q = self.net(torch.from_numpy(grid), torch.from_numpy(vector)).numpy()
        q = np.where(self.shield.allowed(grid), q, -np.inf)
        return q.argmax(axis=1)
