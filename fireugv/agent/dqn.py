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
from ..errors import ConfigError
from .networks import QNetwork
from .shield import shield_for


def resolve_device(name: str) -> torch.device:
    """``learner.device`` as a torch device: ``auto`` is CUDA when torch sees a GPU, else the CPU;
    ``cuda`` without one, or an unknown name, is a ``ConfigError`` saying why."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    try:
        dev = torch.device(name)
    except (RuntimeError, ValueError) as e:
        raise ConfigError(
            f"learner.device: {name!r} is no device; expected cpu, cuda, cuda:N or auto"
        ) from e
    if dev.type not in ("cpu", "cuda"):
        raise ConfigError(f"learner.device: {name!r}; expected cpu, cuda, cuda:N or auto")
    if dev.type == "cuda":
        if not torch.cuda.is_available():
            raise ConfigError(f"learner.device: {name!r}, but torch {torch.__version__} sees no CUDA GPU "
                              "here (use cpu or auto)")  # fmt: skip
        if dev.index is not None and dev.index >= torch.cuda.device_count():
            raise ConfigError(
                f"learner.device: {name!r}, but there are {torch.cuda.device_count()} GPUs"
            )
    return dev


class DQNLearner:
    def __init__(self, cfg: DQNConfig, speed: LearnerConfig | None = None, n_actions: int = 5,
                 grid: int = 64, seed: int = 0, cell: float = 0.125):  # fmt: skip
        self.cfg, self.speed = cfg, speed or LearnerConfig()
        self.device = resolve_device(self.speed.device)
        self.shield = shield_for(cfg, grid, cell, n_actions)  # NoShield: every action allowed
        with torch.random.fork_rng():  # seeded initialisation, torch's global stream left as it was
            torch.manual_seed(seed)
            self.net = QNetwork(n_actions, grid, cfg.hidden, cfg.dueling)
        self.net.to(self.device)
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
    def q_values(self, grid: np.ndarray, velocity: np.ndarray, net=None) -> np.ndarray:
        """Q [B, |A|] for a batch of observations (uint8 grids [B, 2, G, G], velocities [B, 2]),
        from the online net or ``net`` (a copy of it on the CPU: ``fireugv.learner_thread``)."""
        net = self._net if net is None else net
        device = next(net.parameters()).device
        with torch.no_grad(), self._autocast(device):
            return net(*self._tensors(grid, velocity, device)).float().cpu().numpy()

    def act(self, grid: np.ndarray, velocity: np.ndarray, epsilon: float,
            rng: np.random.Generator, net=None) -> np.ndarray:  # fmt: skip
        """Epsilon-greedy actions [B] (int64): greedy from the online net (or ``net``), random with
        ``epsilon``; both among the actions the shield allows."""
        q = self.q_values(grid, velocity, net)
        allowed = self.shield.allowed(grid)
        greedy = np.where(allowed, q, -np.inf).argmax(axis=1)
        explore = rng.random(len(greedy)) < epsilon
        return np.where(explore, self.shield.random_actions(allowed, rng), greedy)

    def random_actions(self, grid: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Uniformly random actions [B] (the warm-up's), among those the shield allows."""
        return self.shield.random_actions(self.shield.allowed(grid), rng)

    # ------------------------------------------------------------------ learning
    def update(self, batch) -> dict:
        """One gradient step on ``batch`` (``fireugv.agent.replay.Batch``); returns the loss, the
        mean Q and the |TD errors| [B] for the replay's priorities."""
        c = self.cfg
        s, v = self._tensors(batch.grid, batch.velocity)
        s2, v2 = self._tensors(batch.next_grid, batch.next_velocity)
        a = self._to(np.asarray(batch.action, dtype=np.int64))
        r = self._to(np.asarray(batch.reward, dtype=np.float32))
        disc = self._to(np.asarray(batch.discount, dtype=np.float32))
        w = self._to(np.asarray(batch.weights, dtype=np.float32))
        allowed = self._to(self.shield.allowed(batch.next_grid))
        with torch.no_grad(), self._autocast():
            q_next = self._target(s2, v2)
            chooser = self._net(s2, v2) if c.double else q_next
            # the next state's max over the actions the shield allows
            chooser = chooser.masked_fill(~allowed, -torch.inf)
            pick = chooser.argmax(dim=1, keepdim=True)
            y = r + disc * q_next.gather(1, pick).squeeze(1)
        with self._autocast():
            q_all = self._net(s, v)
        q = q_all.gather(1, a[:, None]).squeeze(1)
        td = q - y
        loss = (w * F.huber_loss(q, y, reduction="none", delta=c.huber_delta)).mean()
        margin = torch.zeros((), device=self.device)
        if c.demo_weight and batch.demo.any():
            # DQfD's supervised term on the demonstrator's transitions: its action must beat every
            # other by ``demo_margin``, so the greedy policy takes it where TD alone leaves ties
            demo = self._to(np.asarray(batch.demo))
            lifted = q_all + c.demo_margin * (1.0 - F.one_hot(a, q_all.shape[1]).to(q_all.dtype))
            margin = (lifted.max(dim=1).values - q)[demo].sum() / len(q)
            loss = loss + c.demo_weight * margin
        self.optim.zero_grad(set_to_none=True)
        loss.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(self.net.parameters(), c.grad_clip)
        self.optim.step()
        self.updates += 1
        # one copy to the host per update (the priorities need the TD errors): the scalars with it
        scalars = torch.stack(
            [loss.detach(), q.detach().mean(), grad_norm.detach(), margin.detach()]
        )
        host = torch.cat([scalars.float(), td.detach().abs().float()]).cpu().numpy()
        loss_v = float(host[0])
        if not np.isfinite(loss_v):
            raise FloatingPointError(
                f"DQN loss is {loss_v} at update {self.updates}: check rewards and the learning rate"
            )
        return {"loss": loss_v, "q": float(host[1]), "grad_norm": float(host[2]),
                "margin": float(host[3]), "td_abs": host[4:]}  # fmt: skip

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
    def _tensors(self, grid: np.ndarray, velocity: np.ndarray, device: torch.device | None = None):
        device = self.device if device is None else device
        g = self._to(np.ascontiguousarray(grid), device)
        if self._fmt is torch.channels_last:
            g = g.contiguous(memory_format=torch.channels_last)
        return g, self._to(np.asarray(velocity, dtype=np.float32), device)

    def _to(self, array: np.ndarray, device: torch.device | None = None) -> torch.Tensor:
        """A host array on ``device`` (the learner's): through pinned memory, without waiting, to a
        GPU; as a view of the array on the CPU."""
        device = self.device if device is None else device
        t = torch.from_numpy(array)
        if device.type == "cpu":
            return t
        return t.pin_memory().to(device, non_blocking=True)

    def _autocast(self, device: torch.device | None = None):
        if self.speed.bf16:
            return torch.autocast(
                (self.device if device is None else device).type, dtype=torch.bfloat16
            )
        return nullcontext()


def obs_to_arrays(obs: dict) -> tuple[np.ndarray, np.ndarray]:
    """A (batched) observation dict -> (grid uint8 [B, 2, G, G], velocity float32 [B, 2])."""
    occ, heat = np.asarray(obs["occupancy"]), np.asarray(obs["heat"])
    if occ.ndim == 2:
        occ, heat = occ[None], heat[None]
    vel = np.asarray(obs["velocity"], dtype=np.float32).reshape(len(occ), 2)
    return np.stack([occ, heat], axis=1), vel
