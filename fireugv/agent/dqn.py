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

The network's input is the observation ``ObservationConfig`` names: ``obs_to_arrays`` turns the env's
observation dict into the grid channels and the joined vector inputs, in the config's order.
"""

from __future__ import annotations

import copy
from contextlib import nullcontext

import numpy as np
import torch
import torch.nn.functional as F

from ..config import VECTOR_SIZES, DQNConfig, LearnerConfig, ObservationConfig
from ..errors import ConfigError, FireUGVError
from .networks import q_network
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


def bf16_native(device: torch.device) -> bool:
    """Whether ``device`` computes bf16 natively: a CUDA GPU with bf16, or a CPU whose oneDNN has
    bf16 kernels (AVX-512 BF16, AMX). Elsewhere bf16 autocast is emulated, slower than fp32."""
    if device.type == "cuda":
        return bool(torch.cuda.is_bf16_supported())
    if device.type != "cpu":
        return False
    try:
        return bool(torch.backends.mkldnn.is_available() and torch.ops.mkldnn._is_mkldnn_bf16_supported())
    except (AttributeError, RuntimeError):  # a torch build without the probe
        return False


class DQNLearner:
    """The online and target Q-networks of ``cfg`` over the observation ``obs_cfg`` describes
    (default: the paper's), their optimiser, and the shield acting and the targets obey."""

    def __init__(self, cfg: DQNConfig, speed: LearnerConfig | None = None, *,
                 obs_cfg: ObservationConfig | None = None, n_actions: int = 5, seed: int = 0):  # fmt: skip
        self.cfg, self.speed = cfg, speed or LearnerConfig()
        self.obs_cfg = obs_cfg or ObservationConfig()
        self.device = resolve_device(self.speed.device)
        self.shield = shield_for(cfg, self.obs_cfg, n_actions)  # NoShield: every action allowed
        with torch.random.fork_rng():  # seeded initialisation, torch's global stream left as it was
            torch.manual_seed(seed)
            self.net = q_network(cfg, self.obs_cfg, n_actions)
        self.net.to(self.device)
        self.target = copy.deepcopy(self.net).requires_grad_(False)
        self.bf16 = self.speed.bf16 and bf16_native(self.device)  # what the forward passes use
        if self.bf16:
            # autocast casts every weight to bf16 at every forward; the target's change only at a
            # sync, so it keeps them in bf16: the same numbers, one cast per sync, not per update
            self.target.to(torch.bfloat16)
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
    def q_values(self, grid: np.ndarray, vector: np.ndarray, net=None) -> np.ndarray:
        """Q [B, |A|] for a batch of observations (``obs_to_arrays``: uint8 grids [B, C, G, G],
        vector inputs [B, V]), from the online net or ``net`` (a copy of it on the CPU:
        ``fireugv.learner_thread``)."""
        net = self._net if net is None else net
        device = next(net.parameters()).device
        with torch.no_grad():  # fp32, as a policy file evaluates: bf16 autocast would cast every
            # weight per call, twice an fp32 batch-2 forward's time on the CPU
            return net(*self._tensors(grid, vector, device)).float().cpu().numpy()

    def act(self, grid: np.ndarray, vector: np.ndarray, epsilon: float,
            rng: np.random.Generator, net=None) -> np.ndarray:  # fmt: skip
        """Epsilon-greedy actions [B] (int64): greedy from the online net (or ``net``), random with
        ``epsilon``; both among the actions the shield allows."""
        q = self.q_values(grid, vector, net)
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
        s, v = self._tensors(batch.grid, batch.vector)
        s2, v2 = self._tensors(batch.next_grid, batch.next_vector)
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
    def _tensors(self, grid: np.ndarray, vector: np.ndarray, device: torch.device | None = None):
        device = self.device if device is None else device
        g = self._to(np.ascontiguousarray(grid), device)
        if self._fmt is torch.channels_last:
            g = g.contiguous(memory_format=torch.channels_last)
        return g, self._to(np.asarray(vector, dtype=np.float32), device)

    def _to(self, array: np.ndarray, device: torch.device | None = None) -> torch.Tensor:
        """A host array on ``device`` (the learner's): through pinned memory, without waiting, to a
        GPU; as a view of the array on the CPU."""
        device = self.device if device is None else device
        t = torch.from_numpy(array)
        if device.type == "cpu":
            return t
        return t.pin_memory().to(device, non_blocking=True)

    def _autocast(self):
        if self.bf16:
            return torch.autocast(self.device.type, dtype=torch.bfloat16)
        return nullcontext()


def obs_to_arrays(obs: dict, cfg: ObservationConfig) -> tuple[np.ndarray, np.ndarray]:
    """The network's input from an observation dict, single or batched (a leading env axis).

    Parameters
    ----------
    obs : one key per name in ``cfg.channels``, (S, S) or (B, S, S) uint8, and per name in
        ``cfg.vector``, (k,) or (B, k) float32 (k = ``VECTOR_SIZES[name]``); other keys are ignored
    cfg : the observation's config

    Returns
    -------
    grid : (B, C, S, S) uint8, the channels in ``cfg.channels`` order
    vector : (B, V) float32, the vector inputs joined in ``cfg.vector`` order (V = ``cfg.vector_size``)
    """
    n_vector = cfg.vector_size  # a vector input it does not know is a ConfigError
    missing = [k for k in (*cfg.channels, *cfg.vector) if k not in obs]
    if missing:
        raise FireUGVError(
            f"observation: expected the keys env.observation.channels {list(cfg.channels)} and "
            f".vector {list(cfg.vector)} name; {missing} missing (got {sorted(obs)})"
        )
    if not cfg.channels:
        raise ConfigError("env.observation.channels: expected at least one grid channel, got none")
    layers = [np.asarray(obs[k]) for k in cfg.channels]
    if layers[0].ndim == 2:
        layers = [x[None] for x in layers]
    shape = (cfg.size, cfg.size)
    for k, x in zip(cfg.channels, layers):
        if x.ndim != 3 or x.shape[1:] != shape or x.dtype != np.uint8:
            raise FireUGVError(f"observation[{k!r}]: expected (B, {cfg.size}, {cfg.size}) uint8 "
                               f"(env.observation.size), got {x.shape} {x.dtype}")  # fmt: skip
    grid = np.stack(layers, axis=1)
    n = len(grid)
    parts = []
    for k in cfg.vector:
        x = np.asarray(obs[k], dtype=np.float32)
        if x.size != n * VECTOR_SIZES[k]:
            raise FireUGVError(f"observation[{k!r}]: expected {n} x {VECTOR_SIZES[k]} values, "
                               f"got shape {x.shape}")  # fmt: skip
        parts.append(x.reshape(n, VECTOR_SIZES[k]))
    vector = np.concatenate(parts, axis=1) if parts else np.zeros((n, n_vector), np.float32)
    return grid, vector
