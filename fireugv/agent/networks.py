"""The paper's Q-network over the ego grids, the vector inputs joined before the dense layers.

grid uint8 [B, C, 64, 64] (``observation.channels``; the paper's C = 2: occupancy, heat) / 255
  -> conv 32 8x8 stride 4 -> ReLU -> conv 64 4x4 stride 2 -> ReLU -> flatten (64 x 6 x 6)
  -> concat vector [B, V] (``observation.vector``; the paper's: velocity, V = 2)
  -> fc 512 -> ReLU -> fc |A|                                   (or, dueling: V + A - mean A)
"""

from __future__ import annotations

import torch
from torch import nn

from ..config import DQNConfig, ObservationConfig


def conv_out(size: int) -> int:
    """Side of the feature map after the two convolutions."""
    return ((size - 8) // 4 + 1 - 4) // 2 + 1


class QNetwork(nn.Module):
    """Q-values of ``n_actions`` from ``channels`` grids of ``grid`` x ``grid`` cells and a vector
    of ``vector`` features."""

    def __init__(self, n_actions: int = 5, grid: int = 64, hidden: int = 512, dueling: bool = False,
                 channels: int = 2, vector: int = 2):  # fmt: skip
        super().__init__()
        self.n_actions, self.grid, self.hidden, self.dueling = n_actions, grid, hidden, dueling
        self.channels, self.vector = channels, vector
        self.conv = nn.Sequential(
            nn.Conv2d(channels, 32, 8, stride=4), nn.ReLU(),
            nn.Conv2d(32, 64, 4, stride=2), nn.ReLU(), nn.Flatten(),
        )  # fmt: skip
        features = 64 * conv_out(grid) ** 2 + vector
        self.fc = nn.Sequential(nn.Linear(features, hidden), nn.ReLU())
        self.head = nn.Linear(hidden, n_actions)
        self.value = nn.Linear(hidden, 1) if dueling else None

    def forward(self, grid: torch.Tensor, vector: torch.Tensor) -> torch.Tensor:
        """Q-values [B, |A|] (float32) for ``grid`` uint8 [B, C, G, G] and ``vector`` [B, V]."""
        x = self.conv(grid.float() * (1.0 / 255.0))
        h = self.fc(torch.cat([x, vector.to(x.dtype)], dim=1))
        q = self.head(h)
        if self.value is not None:
            q = self.value(h) + q - q.mean(dim=1, keepdim=True)
        return q.float()


def q_network(dqn: DQNConfig, obs: ObservationConfig, n_actions: int = 5) -> QNetwork:
    """The ``QNetwork`` of a DQN config over the observation an ``ObservationConfig`` describes:
    ``len(obs.channels)`` grids of ``obs.size`` cells, ``obs.vector_size`` vector features."""
    return QNetwork(n_actions, obs.size, dqn.hidden, dqn.dueling, channels=len(obs.channels),
                    vector=obs.vector_size)  # fmt: skip
