"""The DQN learner (Mnih et al. 2015) with the paper's settings and the usual options.

One gradient step on a replay batch:

    target  y = r + discount * Q_target(s', argmax_a Q(s', a))     (Double DQN: the online net picks)
            y = r + discount * max_a Q_target(s', a)                (plain DQN, the default)
    loss    mean_i w_i * Huber(Q(s, a_i) - y_i)                     (w_i: PER importance weights, 1 for
                                                                      uniform replay: one code path)

With the forward shield (``dqn.shield``, ``fireugv.agent.shield``) the max and argmax over ``a``
range over the actions allowed in ``s'``, as acting does in ``s``.

``discount`` comes from the replay (gamma^n, 0 after a terminal transition), so n-step returns need
nothing here. Adam, global gradient-norm clipping; the target net is copied every
``target_update`` env steps by the trainer. Speed options (``LearnerConfig``) change how the maths
runs, not what it is: bf16 autocast on AMX, channels-last, ``torch.compile``.
"""

from __future__ import annotations

import copy
from contextlib import nullcontext

import numpy as np
import torch
import torch.nn.functional as F

from ..config import DQNConfig, LearnerConfig
from .networks import QNetwork
from .shield import shield_for


class DQNLearner:
    def __init__(self, cfg: DQNConfig, speed: LearnerConfig | None = None, n_actions: int = 5,
                 grid: int = 64, seed: int = 0, cell: float = 0.125):  # fmt: skip
        self.cfg, self.speed = cfg, speed or LearnerConfig()
        self.shield = shield_for(cfg, grid, cell)  # None: every action always allowed
        with torch.random.fork_rng():  # seeded initialisation, torch's global stream left as it was
            torch.manual_seed(seed)
            self.net = QNetwork(n_actions, grid, cfg.hidden, cfg.dueling)
        self.target = copy.deepcopy(self.net).requires_grad_(False)
        # fused: one kernel for Adam's element-wise maths (its step was 42 % of an update unfused)
        self.optim = torch.optim.Adam(
            self.net.parameters(), lr=cfg.lr, eps=cfg.adam_eps, fused=True
        )
        fmt = torch.channels_last if self.speed.channels_last else torch.contiguous_format
        self._fmt = fmt
        self.net.to(memory_format=fmt)
        self.target.to(memory_format=fmt)
        self._net = torch.compile(self.net) if self.speed.compile else self.net
        self._target = torch.compile(self.target) if self.speed.compile else self.target
        self.updates = 0

    # ------------------------------------------------------------------ acting
    def q_values(self, grid: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        """Q [B, |A|] for a batch of observations (uint8 grids [B, 2, G, G], velocities [B, 2])."""
        with torch.no_grad(), self._autocast():
            return self._net(*self._tensors(grid, velocity)).numpy()

    def act(self, grid: np.ndarray, velocity: np.ndarray, epsilon: float,
            rng: np.random.Generator) -> np.ndarray:  # fmt: skip
        """Epsilon-greedy actions [B] (int64): greedy from the online net, random with ``epsilon``;
        with the shield, both among the allowed actions only."""
        q = self.q_values(grid, velocity)
        allowed = None if self.shield is None else self.shield.allowed(grid)
        greedy = (q if allowed is None else np.where(allowed, q, -np.inf)).argmax(axis=1)
        explore = rng.random(len(greedy)) < epsilon
        return np.where(explore, self._random(allowed, len(greedy), rng), greedy)

    def random_actions(self, grid: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Uniformly random actions [B] (the warm-up's), among the allowed ones with the shield."""
        allowed = None if self.shield is None else self.shield.allowed(grid)
        return self._random(allowed, len(grid), rng)

    def _random(self, allowed: np.ndarray | None, n: int, rng: np.random.Generator) -> np.ndarray:
        if allowed is None:
            return rng.integers(self.net.n_actions, size=n)
        return self.shield.random_actions(allowed, rng)

    # ------------------------------------------------------------------ learning
    def update(self, batch) -> dict:
        """One gradient step on ``batch`` (``fireugv.agent.replay.Batch``); returns the loss, the
        mean Q and the |TD errors| [B] for the replay's priorities."""
        c = self.cfg
        s, v = self._tensors(batch.grid, batch.velocity)
        s2, v2 = self._tensors(batch.next_grid, batch.next_velocity)
        a = torch.as_tensor(batch.action, dtype=torch.int64)
        r = torch.as_tensor(batch.reward, dtype=torch.float32)
        disc = torch.as_tensor(batch.discount, dtype=torch.float32)
        w = torch.as_tensor(batch.weights, dtype=torch.float32)
        allowed = (
            None if self.shield is None else torch.from_numpy(self.shield.allowed(batch.next_grid))
        )
        with torch.no_grad(), self._autocast():
            q_next = self._target(s2, v2)
            chooser = self._net(s2, v2) if c.double else q_next
            if allowed is not None:  # the next state's max over the actions the shield allows
                chooser = chooser.masked_fill(~allowed, -torch.inf)
            pick = chooser.argmax(dim=1, keepdim=True)
            y = r + disc * q_next.gather(1, pick).squeeze(1)
        with self._autocast():
            q_all = self._net(s, v)
        q = q_all.gather(1, a[:, None]).squeeze(1)
        td = q - y
        loss = (w * F.huber_loss(q, y, reduction="none", delta=c.huber_delta)).mean()
        margin = torch.zeros(())
        if c.demo_weight and batch.demo.any():
            # DQfD's supervised term on the demonstrator's transitions: its action must beat every
            # other by ``demo_margin``, so the greedy policy takes it where TD alone leaves ties
            demo = torch.as_tensor(batch.demo)
            lifted = q_all + c.demo_margin * (1.0 - F.one_hot(a, q_all.shape[1]).to(q_all.dtype))
            margin = (lifted.max(dim=1).values - q)[demo].sum() / len(q)
            loss = loss + c.demo_weight * margin
        self.optim.zero_grad(set_to_none=True)
        loss.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(self.net.parameters(), c.grad_clip)
        self.optim.step()
        self.updates += 1
        loss_v = float(loss.detach())
        if not np.isfinite(loss_v):
            raise FloatingPointError(
                f"DQN loss is {loss_v} at update {self.updates}: check rewards and the learning rate"
            )
        return {"loss": loss_v, "q": float(q.detach().mean()), "grad_norm": float(grad_norm),
                "margin": float(margin.detach()), "td_abs": td.detach().abs().numpy()}  # fmt: skip

    def sync_target(self) -> None:
        self.target.load_state_dict(self.net.state_dict())

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        return {"net": self.net.state_dict(), "target": self.target.state_dict(),
                "optim": self.optim.state_dict(), "updates": self.updates}  # fmt: skip

    def load_state_dict(self, d: dict) -> None:
        self.net.load_state_dict(d["net"])
        self.target.load_state_dict(d["target"])
        self.optim.load_state_dict(d["optim"])
        self.updates = int(d["updates"])

    # ------------------------------------------------------------------ pieces
    def _tensors(self, grid: np.ndarray, velocity: np.ndarray):
        g = torch.from_numpy(np.ascontiguousarray(grid))
        if self._fmt is torch.channels_last:
            g = g.contiguous(memory_format=torch.channels_last)
        return g, torch.as_tensor(velocity, dtype=torch.float32)

    def _autocast(self):
        if self.speed.bf16:
            return torch.autocast("cpu", dtype=torch.bfloat16)
        return nullcontext()


def obs_to_arrays(obs: dict) -> tuple[np.ndarray, np.ndarray]:
    """A (batched) observation dict -> (grid uint8 [B, 2, G, G], velocity float32 [B, 2])."""
    occ, heat = np.asarray(obs["occupancy"]), np.asarray(obs["heat"])
    if occ.ndim == 2:
        occ, heat = occ[None], heat[None]
    vel = np.asarray(obs["velocity"], dtype=np.float32).reshape(len(occ), 2)
    return np.stack([occ, heat], axis=1), vel
