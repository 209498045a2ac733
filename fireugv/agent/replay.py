"""Experience replay for the DQN: proportional prioritized replay and its uniform special case.

Prioritized experience replay (Schaul et al., "Prioritized Experience Replay", ICLR 2016) replays
transition ``i`` with probability

    P(i) = p_i^alpha / sum_k p_k^alpha,        p_i = |delta_i| + eps,

where ``delta_i`` is the transition's latest TD error (the *proportional* variant). A new
transition has no TD error yet and enters at the maximal priority ``max_k p_k`` of the buffer, so
it is replayed at least once. A minibatch of ``B`` is drawn stratified: ``[0, sum_k p_k^alpha)``
is split into ``B`` equal segments, one value is drawn uniformly from each, and the transition
whose cumulative-priority interval holds it is found in a sum tree in O(log N). Prioritized
sampling changes the distribution the updates see; importance-sampling weights correct it,

    w_i = (N P(i))^-beta / max_j w_j,

normalised by the largest weight, that of the least likely transition (a min tree), so updates
only ever scale down. ``beta`` is annealed linearly from ``beta0`` to ``beta1`` (<= 1) over
``beta_steps`` and then held. Uniform replay is the degenerate case, ``P(i) = 1/N``, ``w_i = 1``
and a priority update that does nothing, so the learner has one code path.

Storage
-------
An observation is what the network reads (``fireugv.agent.dqn.obs_to_arrays``): ``channels`` grids
of ``grid_size`` x ``grid_size`` uint8 and ``vector`` float32 inputs, as many as the observation
config names (``len(observation.channels)``, ``observation.vector_size``). Observations are stored
once. Each sub-env of the vector env owns a column of ring arrays shaped ``(T, n_envs, ...)`` with
``T = ceil(capacity / n_envs)`` and its own write cursor, so a sub-env whose step is not a real
transition (``valid`` False: Gymnasium's NEXT_STEP autoreset step) is skipped without leaving a
hole in its stream. Row ``t`` of a column holds the transition from the observation in that row;
its next observation is row ``t + 1`` of the same column. The one exception is an episode end:
after termination the next observation does not matter (discount 0); after truncation (a time
limit: bootstrap) the final observation is kept in a small side table of ``_FinalObservations``,
freed when the row is overwritten.

A transition becomes sampleable ("ready") once its n-step window is known: ``n_step`` rewards and
the observation after them written, or an episode end within the window. The newest rows of each
column wait. Rows are overwritten oldest first, and a window only reads rows written after its
own, so a sampled transition never reads a row that wrap-around replaced. With ``n_step`` > 1 the
sampled reward is ``sum_{k < n'} gamma^k r_{t+k}``, stopping at the episode end, ``n' <= n_step``
the steps taken, and the discount is ``gamma^n' (1 - terminated)``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from .segment_tree import MaxTree, MinTree, SegmentTree, SumTree

# a state written before the observation was configurable: its keys, and the observation it held
_OLD_KEYS = {
    "velocity": "vector",
    "finals_velocity": "finals_vector",
    "last_velocity": "last_vector",
}
_OLD_CONFIG = {"channels": 2, "vector": 2}  # occupancy and heat; the velocity


# ---------------------------------------------------------------------------------------------
# storage


@dataclass(frozen=True, eq=False)
class Batch:
    """A minibatch of (n-step) transitions; ``B`` the batch size, ``C`` the grid channels, ``S``
    the grid size (64), ``V`` the vector inputs (``observation.channels``, ``.size``, ``.vector``).

    grid : (B, C, S, S) uint8        observation grids, in ``observation.channels`` order
    vector : (B, V) float32          the observation's vector inputs (the paper's: v [m/s], w [rad/s])
    action : (B,) int64              action taken
    reward : (B,) float32            n-step return ``sum_{k<n'} gamma^k r_{t+k}``
    next_grid : (B, C, S, S) uint8   observation ``n'`` steps later (zeros after termination)
    next_vector : (B, V) float32     ... its vector inputs
    discount : (B,) float32          ``gamma^n' (1 - terminated)``: the bootstrap factor
    weights : (B,) float32           importance-sampling weights (all 1 for uniform replay)
    indices : (B,) int64             buffer slots, for ``update_priorities``
    demo : (B,) bool                 the action was a demonstrator's (``add(..., demo=)``)
    """

    grid: np.ndarray
    vector: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    next_grid: np.ndarray
    next_vector: np.ndarray
    discount: np.ndarray
    weights: np.ndarray
    indices: np.ndarray
    demo: np.ndarray


@dataclass(frozen=True, eq=False)
class _Rows:
    """The checked rows of one ``add`` call, for the valid sub-envs ``envs`` only."""

    envs: np.ndarray  # (k,) int64
    grid: np.ndarray  # (k, C, S, S) uint8
    vector: np.ndarray  # (k, V) float32
    action: np.ndarray  # (k,) int64
    reward: np.ndarray  # (k,) float32
    next_grid: np.ndarray  # (k, C, S, S) uint8
    next_vector: np.ndarray  # (k, V) float32
    terminated: np.ndarray  # (k,) bool
    truncated: np.ndarray  # (k,) bool (False where terminated: termination takes precedence)
    demo: np.ndarray  # (k,) bool


class _FinalObservations:
    """Side table of the final observations of truncated episodes; grows when full."""

    def __init__(self, grid_size: int, channels: int, vector: int, size: int = 64):
        self.grid = np.zeros((size, channels, grid_size, grid_size), dtype=np.uint8)
        self.vector = np.zeros((size, vector), dtype=np.float32)
        self.used = np.zeros(size, dtype=bool)

    def put(self, grid: np.ndarray, vector: np.ndarray) -> np.ndarray:
        """Store k observations; returns their ids ((k,) int32)."""
        free = np.flatnonzero(~self.used)
        if free.size < len(grid):
            self._grow(len(self.used) - free.size + len(grid))
            free = np.flatnonzero(~self.used)
        ids = free[: len(grid)]
        self.grid[ids], self.vector[ids], self.used[ids] = grid, vector, True
        return ids.astype(np.int32)

    def free(self, ids: np.ndarray) -> None:
        self.used[ids] = False

    def _grow(self, needed: int) -> None:
        size = max(2 * len(self.used), needed)
        pad = size - len(self.used)
        self.grid = np.concatenate([self.grid, np.zeros((pad, *self.grid.shape[1:]), np.uint8)])
        self.vector = np.concatenate(
            [self.vector, np.zeros((pad, *self.vector.shape[1:]), np.float32)]
        )
        self.used = np.concatenate([self.used, np.zeros(pad, bool)])


class _Storage:
    """Ring storage of single observations per sub-env; subclasses choose how to sample.

    Parameters
    ----------
    capacity : transitions held (rounded up to a multiple of ``n_envs``)
    n_envs : sub-envs of the vector env feeding ``add``
    n_step : steps of the return (1: one-step TD)
    gamma : discount per step
    seed : seed of the buffer's own generator (sampling only)
    grid_size : side S of the (S, S) grid channels
    channels : C, the grid channels of an observation (``len(observation.channels)``)
    vector : V, its vector inputs (``observation.vector_size``)
    """

    def __init__(
        self,
        capacity: int,
        n_envs: int = 1,
        *,
        n_step: int = 1,
        gamma: float = 0.99,
        seed: int = 0,
        grid_size: int = 64,
        channels: int = 2,
        vector: int = 2,
    ):
        name = type(self).__name__
        if channels < 1:
            raise ValueError(f"{name}: channels: expected >= 1, got {channels}")
        if vector < 0:
            raise ValueError(f"{name}: vector: expected >= 0, got {vector}")
        self.channels, self.vector = int(channels), int(vector)
        if n_envs < 1:
            raise ValueError(f"{name}: n_envs: expected >= 1, got {n_envs}")
        if n_step < 1:
            raise ValueError(f"{name}: n_step: expected >= 1, got {n_step}")
        if not 0.0 <= gamma <= 1.0:
            raise ValueError(f"{name}: gamma: expected in [0, 1], got {gamma}")
        self.n_envs, self.n_step, self.gamma, self.grid_size = (
            int(n_envs),
            int(n_step),
            gamma,
            grid_size,
        )
        self.rows = -(-int(capacity) // self.n_envs)
        if self.rows <= self.n_step:
            raise ValueError(
                f"{name}: capacity: expected > n_envs * n_step = {self.n_envs * self.n_step}, "
                f"got {capacity}"
            )
        self.capacity = self.rows * self.n_envs
        self._rng = np.random.default_rng(seed)
        self._allocate()

    def _allocate(self) -> None:
        shape, s, c, v = (self.rows, self.n_envs), self.grid_size, self.channels, self.vector
        self._grid = np.zeros((*shape, c, s, s), dtype=np.uint8)
        self._vector = np.zeros((*shape, v), dtype=np.float32)
        self._action = np.zeros(shape, dtype=np.int64)
        self._demo = np.zeros(shape, dtype=bool)
        self._reward = np.zeros(shape, dtype=np.float32)
        self._terminated = np.zeros(shape, dtype=bool)
        self._truncated = np.zeros(shape, dtype=bool)
        self._final_id = np.full(shape, -1, dtype=np.int32)  # row -> _FinalObservations id
        self._ready = np.zeros(shape, dtype=bool)
        self._finals = _FinalObservations(s, c, v)
        self._cursor = np.zeros(self.n_envs, dtype=np.int64)  # next row to write, per sub-env
        self._written = np.zeros(self.n_envs, dtype=np.int64)  # rows ever written, per sub-env
        self._pending = np.zeros(self.n_envs, dtype=np.int64)  # newest rows not yet ready
        # next observation of each sub-env's last transition, to check the stream has no gap
        self._last_grid = np.zeros((self.n_envs, c, s, s), dtype=np.uint8)
        self._last_vector = np.zeros((self.n_envs, v), dtype=np.float32)
        self._continues = np.zeros(self.n_envs, dtype=bool)

    def __len__(self) -> int:
        """Number of sampleable transitions."""
        return int(self._ready.sum())

    def stored_actions(self) -> np.ndarray:
        """(len,) the actions of the sampleable transitions (in storage order)."""
        return self._action[self._ready]

    def stored_demo(self) -> np.ndarray:
        """(len,) bool: which of those were a demonstrator's (in the same order)."""
        return self._demo[self._ready]

    def nbytes(self) -> int:
        """Bytes held by the buffer's arrays."""
        arrays = [v for v in vars(self).values() if isinstance(v, np.ndarray)]
        arrays += [self._finals.grid, self._finals.vector, self._finals.used]
        arrays += [t.nodes for t in vars(self).values() if isinstance(t, SegmentTree)]
        return int(sum(a.nbytes for a in arrays))

    # -- adding --------------------------------------------------------------------------------

    def add(
        self,
        obs: tuple[np.ndarray, np.ndarray],
        action: np.ndarray,
        reward: np.ndarray,
        next_obs: tuple[np.ndarray, np.ndarray],
        terminated: np.ndarray,
        truncated: np.ndarray,
        valid: np.ndarray | None = None,
        demo: np.ndarray | None = None,
    ) -> None:
        """Store one vector-env step: the rows of the sub-envs where ``valid`` is True.

        Parameters
        ----------
        obs, next_obs : (grid (n_envs, C, S, S) uint8, vector (n_envs, V) float32), as
            ``obs_to_arrays`` returns them. Sub-env ``e``'s ``obs`` must be its ``next_obs`` of
            the previous transition unless that one ended the episode. ``next_obs`` is kept only
            on truncation.
        action : (n_envs,) int; reward : (n_envs,) finite float
        terminated, truncated : (n_envs,) bool, Gymnasium's episode ends (both: terminated)
        valid : (n_envs,) bool, which rows are real transitions (default: all)
        demo : (n_envs,) bool, which actions were a demonstrator's (default: none)
        """
        rows = self._check_add(obs, action, reward, next_obs, terminated, truncated, valid, demo)
        if not rows.envs.size:
            return
        self._check_continuity(rows)
        envs, t = rows.envs, self._cursor[rows.envs]
        self._evict(t, envs)
        self._grid[t, envs], self._vector[t, envs] = rows.grid, rows.vector
        self._action[t, envs], self._reward[t, envs] = rows.action, rows.reward
        self._demo[t, envs] = rows.demo
        self._terminated[t, envs], self._truncated[t, envs] = rows.terminated, rows.truncated
        cut = rows.truncated
        if cut.any():
            final = self._finals.put(rows.next_grid[cut], rows.next_vector[cut])
            self._final_id[t[cut], envs[cut]] = final
        ended = rows.terminated | rows.truncated
        self._last_grid[envs[~ended]] = rows.next_grid[~ended]
        self._last_vector[envs[~ended]] = rows.next_vector[~ended]
        self._continues[envs] = ~ended
        self._complete(t, envs, ended)
        self._cursor[envs] = (t + 1) % self.rows
        self._written[envs] += 1

    def cut(self) -> None:
        """End every sub-env's stream at its newest transition, as a time limit would (truncated:
        bootstrapped from the next observation it was given). A resumed run starts new episodes, so
        the streams it continues are not the ones the buffer holds."""
        envs = np.flatnonzero(self._continues)
        if not envs.size:
            return
        t = (self._cursor[envs] - 1) % self.rows
        self._truncated[t, envs] = True
        self._final_id[t, envs] = self._finals.put(self._last_grid[envs], self._last_vector[envs])
        pending = self._pending[envs]
        done_t = [t[k < pending] - k for k in range(self.n_step)]
        done_e = [envs[k < pending] for k in range(self.n_step)]
        done_rows, done_envs = np.concatenate(done_t) % self.rows, np.concatenate(done_e)
        self._ready[done_rows, done_envs] = True
        self._on_ready(done_rows * self.n_envs + done_envs)
        self._pending[envs] = 0
        self._continues[envs] = False

    def _evict(self, t: np.ndarray, envs: np.ndarray) -> None:
        """Forget the oldest rows ``(t, envs)`` before they are overwritten."""
        was_ready = self._ready[t, envs]
        self._ready[t, envs] = False
        final = self._final_id[t, envs]
        self._finals.free(final[final >= 0])
        self._final_id[t, envs] = -1
        self._on_evict((t * self.n_envs + envs)[was_ready])

    def _complete(self, t: np.ndarray, envs: np.ndarray, ended: np.ndarray) -> None:
        """Mark ready the rows whose n-step window the new rows ``(t, envs)`` complete."""
        n = self.n_step
        pending = self._pending[envs] + 1  # waiting rows t - pending + 1 .. t
        # the row n back now has its n rewards, and its n-th next observation in row t
        full = pending > n
        done_t, done_e = [t[full] - n], [envs[full]]
        # an episode end completes every waiting row: its window stops at the end
        for k in range(n):
            sel = ended & (k < pending)
            done_t.append(t[sel] - k)
            done_e.append(envs[sel])
        self._pending[envs] = np.where(ended, 0, np.minimum(pending, n))
        done_rows, done_envs = np.concatenate(done_t) % self.rows, np.concatenate(done_e)
        self._ready[done_rows, done_envs] = True
        self._on_ready(done_rows * self.n_envs + done_envs)

    def _check_add(
        self, obs, action, reward, next_obs, terminated, truncated, valid, demo
    ) -> _Rows:
        grid, vector = self._observation(obs, "obs")
        next_grid, next_vector = self._observation(next_obs, "next_obs")
        n = self.n_envs
        action = _vector(action, "action", n, np.integer)
        reward = _vector(reward, "reward", n, np.number).astype(np.float32)
        terminated = _vector(terminated, "terminated", n, np.bool_)
        truncated = _vector(truncated, "truncated", n, np.bool_)
        valid = np.ones(n, bool) if valid is None else _vector(valid, "valid", n, np.bool_)
        demo = np.zeros(n, bool) if demo is None else _vector(demo, "demo", n, np.bool_)
        if (action[valid] < 0).any():
            raise ValueError(f"add: action: expected >= 0, got {action}")
        for name, value in (("reward", reward), ("obs vector", vector)):
            if not np.isfinite(value[valid]).all():
                raise ValueError(f"add: {name}: expected finite values, got {value}")
        envs = np.flatnonzero(valid)
        return _Rows(
            envs=envs,
            grid=grid[envs],
            vector=vector[envs],
            action=action[envs].astype(np.int64),
            reward=reward[envs],
            next_grid=next_grid[envs],
            next_vector=next_vector[envs],
            terminated=terminated[envs],
            truncated=truncated[envs] & ~terminated[envs],  # termination takes precedence
            demo=demo[envs],
        )

    def _observation(self, obs, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The (grid, vector) pair ``obs`` of ``add``, checked against the buffer's shapes."""
        if not isinstance(obs, (tuple, list)) or len(obs) != 2:
            kind = type(obs).__name__
            raise ValueError(
                f"add: {name}: expected a (grid, vector) pair (obs_to_arrays), got {kind}"
            )
        n, c, s = self.n_envs, self.channels, self.grid_size
        grid = _array(obs[0], (n, c, s, s), np.uint8, f"{name} grid")
        vector = _array(obs[1], (n, self.vector), np.float32, f"{name} vector")
        return grid, vector

    def _check_continuity(self, rows: _Rows) -> None:
        """Row t + 1 stands for row t's next observation: a gap in a stream would be silent."""
        cont = self._continues[rows.envs]
        same_grid = (rows.grid == self._last_grid[rows.envs]).all(axis=(1, 2, 3))
        same_vector = (rows.vector == self._last_vector[rows.envs]).all(axis=1)
        gap = cont & ~(same_grid & same_vector)
        if gap.any():
            e = int(rows.envs[np.argmax(gap)])
            raise ValueError(
                f"add: obs[{e}]: expected next_obs[{e}] of sub-env {e}'s previous transition, "
                "which did not end the episode, got a different observation (was valid False "
                "mid-episode, or the sub-envs reordered?)"
            )

    # -- sampling ------------------------------------------------------------------------------

    def sample(self, batch_size: int, step: int = 0) -> Batch:
        """Draw ``batch_size`` transitions (with replacement); ``step`` the global env step."""
        if batch_size < 1:
            raise ValueError(f"sample: batch_size: expected >= 1, got {batch_size}")
        if not self._ready.any():
            raise ValueError(
                "sample: the buffer holds no sampleable transition yet (each sub-env's newest "
                f"{self.n_step} row(s) wait for their next observation unless the episode ended)"
            )
        indices, weights = self._draw(batch_size, step)
        return self._gather(indices, weights)

    def _gather(self, indices: np.ndarray, weights: np.ndarray) -> Batch:
        t, e = np.divmod(indices, self.n_envs)
        window = (t[:, None] + np.arange(self.n_step)) % self.rows  # (B, n) rows t .. t+n-1
        col = e[:, None]
        ended = self._terminated[window, col] | self._truncated[window, col]
        inside = (np.cumsum(ended, axis=1) - ended) == 0  # up to and including the first end
        n_eff = inside.sum(axis=1)
        discounts = self.gamma ** np.arange(self.n_step)
        reward = np.where(inside, self._reward[window, col] * discounts, 0.0).sum(axis=1)
        last = (t + n_eff - 1) % self.rows
        terminated, truncated = self._terminated[last, e], self._truncated[last, e]
        bootstrap = ~(terminated | truncated)  # the window ran n steps inside the episode
        nxt = (t + n_eff)[bootstrap] % self.rows
        next_grid = np.zeros((len(t), *self._grid.shape[2:]), dtype=np.uint8)
        next_vector = np.zeros((len(t), self.vector), dtype=np.float32)
        next_grid[bootstrap] = self._grid[nxt, e[bootstrap]]
        next_vector[bootstrap] = self._vector[nxt, e[bootstrap]]
        final = self._final_id[last[truncated], e[truncated]]
        next_grid[truncated] = self._finals.grid[final]
        next_vector[truncated] = self._finals.vector[final]
        return Batch(
            grid=self._grid[t, e],
            vector=self._vector[t, e],
            action=self._action[t, e],
            reward=reward.astype(np.float32),
            next_grid=next_grid,
            next_vector=next_vector,
            discount=(self.gamma**n_eff * ~terminated).astype(np.float32),
            weights=weights.astype(np.float32),
            indices=indices.astype(np.int64),
            demo=self._demo[t, e],
        )

    # -- sampler hooks -------------------------------------------------------------------------

    def _draw(self, batch_size: int, step: int) -> tuple[np.ndarray, np.ndarray]:
        """(indices (B,) int64 of ready slots, weights (B,))."""
        raise NotImplementedError

    def _on_ready(self, idx: np.ndarray) -> None:
        """Slots ``idx`` (flat ``t * n_envs + e``) became sampleable."""

    def _on_evict(self, idx: np.ndarray) -> None:
        """Ready slots ``idx`` are about to be overwritten."""

    def _config(self) -> dict:
        return {
            "kind": type(self).__name__,
            "capacity": self.capacity,
            "n_envs": self.n_envs,
            "n_step": self.n_step,
            "gamma": self.gamma,
            "grid_size": self.grid_size,
            "channels": self.channels,
            "vector": self.vector,
        }

    def _sampler_state(self) -> dict[str, np.ndarray]:
        return {}

    def _load_sampler_state(self, state: dict[str, np.ndarray]) -> None:
        pass

    # -- checkpoints ---------------------------------------------------------------------------

    def state_dict(self) -> dict[str, np.ndarray]:
        """Everything needed to resume, as numpy arrays (``np.savez``-able without pickle).

        The large arrays are views of the buffer's storage: save or copy them before the next
        ``add``.
        """
        filled = int(min(self._written.max(), self.rows))
        state = {
            "config": np.array(json.dumps(self._config())),
            "rng": np.array(json.dumps(self._rng.bit_generator.state)),
            "finals_grid": self._finals.grid,
            "finals_vector": self._finals.vector,
            "finals_used": self._finals.used,
        }
        for name in _ROW_ARRAYS:
            state[name] = getattr(self, "_" + name)[:filled]
        for name in _ENV_ARRAYS:
            state[name] = getattr(self, "_" + name)
        return {**state, **self._sampler_state()}

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        """Restore ``state_dict()`` of a buffer built with the same parameters. A state written
        before the observation was configurable (``velocity`` arrays, no ``channels`` or ``vector``
        in its config) holds the paper's observation: two channels, the velocity's two values."""
        state = {_OLD_KEYS.get(k, k): v for k, v in state.items()}
        ours = self._config()
        theirs = {**_OLD_CONFIG, **json.loads(str(state["config"]))}
        for key, value in ours.items():
            if theirs.get(key) != value:
                what = {"channels": " grid channels (env.observation.channels)",
                        "vector": " vector inputs (env.observation.vector)"}.get(key, "")  # fmt: skip
                raise ValueError(
                    f"load_state_dict: {key}: expected {value!r}{what} (this buffer), "
                    f"got {theirs.get(key)!r} (the state)"
                )
        self._allocate()
        filled = len(state["grid"])
        for name in _ROW_ARRAYS:
            if name in _OPTIONAL and name not in state:
                continue  # a checkpoint from before the field existed: its default (all False)
            getattr(self, "_" + name)[:filled] = state[name]
        for name in _ENV_ARRAYS:
            getattr(self, "_" + name)[:] = state[name]
        self._finals.grid = np.array(state["finals_grid"])
        self._finals.vector = np.array(state["finals_vector"])
        self._finals.used = np.array(state["finals_used"])
        self._rng.bit_generator.state = json.loads(str(state["rng"]))
        self._load_sampler_state(state)

    def save(self, path: str | Path) -> None:
        """Write ``state_dict()`` to one ``.npz`` atomically (a temporary file, then rename)."""
        path = Path(path)
        tmp = path.with_name(path.name + ".tmp")
        with open(tmp, "wb") as f:
            np.savez(f, **self.state_dict())
        os.replace(tmp, path)

    def load(self, path: str | Path) -> None:
        """Restore a buffer written by ``save``; a file of another buffer is a ``ValueError``
        naming it and the parameter that differs."""
        with np.load(path, allow_pickle=False) as data:
            state = {k: data[k] for k in data.files}
        try:
            self.load_state_dict(state)
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from e


# the arrays a checkpoint holds: per row (the filled rows only) and per sub-env
_ROW_ARRAYS = "grid vector action reward terminated truncated final_id ready demo".split()
_OPTIONAL = {"demo"}  # added after checkpoints existed
_ENV_ARRAYS = "cursor written pending last_grid last_vector continues".split()


def _array(value, shape: tuple, dtype: type, name: str) -> np.ndarray:
    value = np.asarray(value)
    if value.shape != shape or value.dtype != dtype:
        raise ValueError(
            f"add: {name}: expected shape {shape} {np.dtype(dtype)}, got {value.shape} {value.dtype}"
        )
    return value


def _vector(value, name: str, n: int, kind: type) -> np.ndarray:
    value = np.asarray(value)
    if value.shape != (n,) or not np.issubdtype(value.dtype, kind):
        raise ValueError(
            f"add: {name}: expected shape ({n},) {kind.__name__}, got {value.shape} {value.dtype}"
        )
    return value


# ---------------------------------------------------------------------------------------------
# samplers


class PrioritizedReplay(_Storage):
    """Proportional prioritized replay (Schaul et al. 2016), stratified, with annealed beta.

    Parameters
    ----------
    capacity, n_envs, n_step, gamma, seed, grid_size, channels, vector : as ``_Storage``
    alpha : priority exponent (0: uniform); the paper's 0.6 for the proportional variant
    beta0, beta1 : importance-sampling exponent at step 0 and from ``beta_steps`` on (<= 1)
    beta_steps : [env steps] length of the linear anneal; set it to the run's total steps
    eps : added to |TD error| so no transition has zero priority
    """

    def __init__(
        self,
        capacity: int,
        n_envs: int = 1,
        *,
        alpha: float = 0.6,
        beta0: float = 0.4,
        beta1: float = 1.0,
        beta_steps: int = 100_000,
        eps: float = 1e-6,
        n_step: int = 1,
        gamma: float = 0.99,
        seed: int = 0,
        grid_size: int = 64,
        channels: int = 2,
        vector: int = 2,
    ):
        if alpha < 0:
            raise ValueError(f"PrioritizedReplay: alpha: expected >= 0, got {alpha}")
        if not 0.0 <= beta0 <= beta1 <= 1.0:
            raise ValueError(
                f"PrioritizedReplay: beta0, beta1: expected 0 <= beta0 <= beta1 <= 1, got {beta0}, {beta1}"
            )
        if beta_steps < 1:
            raise ValueError(f"PrioritizedReplay: beta_steps: expected >= 1, got {beta_steps}")
        if not eps > 0:
            raise ValueError(f"PrioritizedReplay: eps: expected > 0, got {eps}")
        self.alpha, self.eps = alpha, eps
        self.beta0, self.beta1, self.beta_steps = beta0, beta1, int(beta_steps)
        super().__init__(capacity, n_envs, n_step=n_step, gamma=gamma, seed=seed,
                         grid_size=grid_size, channels=channels, vector=vector)  # fmt: skip
        self._sum = SumTree(self.capacity)  # p_i^alpha
        self._min = MinTree(self.capacity)  # p_i^alpha
        self._max = MaxTree(self.capacity)  # p_i, the raw scale

    def beta(self, step: int) -> float:
        """Importance-sampling exponent at global ``step``: linear beta0 -> beta1, then held."""
        frac = min(max(step, 0) / self.beta_steps, 1.0)
        return self.beta0 + frac * (self.beta1 - self.beta0)

    def max_priority(self) -> float:
        """Largest raw priority ``p_i`` in the buffer (1 while none is stored): a new one's."""
        top = self._max.max()
        return top if top > 0 else 1.0

    def priorities(self, indices: np.ndarray) -> np.ndarray:
        """Raw priorities ``p_i`` of slots ``indices`` (0 where not sampleable)."""
        return np.maximum(self._max.values(indices), 0.0)

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        """Set ``p_i = |td_i| + eps`` for the sampled ``indices`` ((B,) int, (B,) float).

        Slots overwritten since they were sampled are skipped; a repeated index keeps its last.
        """
        indices, td = np.asarray(indices), np.asarray(td_errors, dtype=np.float64)
        if indices.shape != td.shape or indices.ndim != 1 or indices.dtype.kind not in "iu":
            raise ValueError(
                "update_priorities: expected (B,) integer indices and (B,) td_errors, "
                f"got {indices.shape} {indices.dtype} and {td.shape}"
            )
        if not np.isfinite(td).all():
            raise ValueError(f"update_priorities: td_errors: expected finite values, got {td}")
        ready = self._ready.ravel()[indices]
        self._set(indices[ready], np.abs(td[ready]) + self.eps)

    def _set(self, idx: np.ndarray, priority: np.ndarray) -> None:
        self._sum.update(idx, priority**self.alpha)
        self._min.update(idx, priority**self.alpha)
        self._max.update(idx, priority)

    def _on_ready(self, idx: np.ndarray) -> None:
        self._set(idx, np.full(idx.shape, self.max_priority()))

    def _on_evict(self, idx: np.ndarray) -> None:
        for tree in (self._sum, self._min, self._max):
            tree.clear(idx)

    def _draw(self, batch_size: int, step: int) -> tuple[np.ndarray, np.ndarray]:
        segment = self._sum.total() / batch_size
        prefix = (np.arange(batch_size) + self._rng.random(batch_size)) * segment
        indices = self._sum.find_prefixsum(prefix)
        # w_i / max_j w_j = (N P(i))^-beta / (N P_min)^-beta = (p_i^a / p_min^a)^-beta
        weights = (self._sum.values(indices) / self._min.min()) ** -self.beta(step)
        return indices, weights

    def _config(self) -> dict:
        return {
            **super()._config(),
            "alpha": self.alpha,
            "beta0": self.beta0,
            "beta1": self.beta1,
            "beta_steps": self.beta_steps,
            "eps": self.eps,
        }

    def _sampler_state(self) -> dict[str, np.ndarray]:
        return {
            "sum_tree": self._sum.nodes,
            "min_tree": self._min.nodes,
            "max_tree": self._max.nodes,
        }

    def _load_sampler_state(self, state: dict[str, np.ndarray]) -> None:
        self._sum.load(state["sum_tree"])
        self._min.load(state["min_tree"])
        self._max.load(state["max_tree"])


class UniformReplay(_Storage):
    """Uniform replay: prioritized replay with P(i) = 1/N, weights of 1, no priority update."""

    def beta(self, step: int) -> float:
        """0: the weights are all 1."""
        return 0.0

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        """No-op: every transition keeps the same priority."""

    def _draw(self, batch_size: int, step: int) -> tuple[np.ndarray, np.ndarray]:
        ready = np.flatnonzero(self._ready)
        indices = ready[self._rng.integers(0, ready.size, batch_size)]
        return indices, np.ones(batch_size)


Replay = PrioritizedReplay | UniformReplay


def make_replay(
    kind: Literal["per", "uniform"],
    capacity: int,
    n_envs: int = 1,
    *,
    alpha: float = 0.6,
    beta0: float = 0.4,
    beta1: float = 1.0,
    beta_steps: int = 100_000,
    eps: float = 1e-6,
    n_step: int = 1,
    gamma: float = 0.99,
    seed: int = 0,
    grid_size: int = 64,
    channels: int = 2,
    vector: int = 2,
) -> Replay:
    """The replay buffer ``kind`` ("per" or "uniform"; uniform ignores the priority parameters)
    for observations of ``channels`` grids of ``grid_size`` cells and ``vector`` inputs."""
    storage = dict(n_step=n_step, gamma=gamma, seed=seed, grid_size=grid_size, channels=channels,
                   vector=vector)  # fmt: skip
    priority = dict(alpha=alpha, beta0=beta0, beta1=beta1, beta_steps=beta_steps, eps=eps)
    if kind == "per":
        return PrioritizedReplay(capacity, n_envs, **priority, **storage)
    if kind == "uniform":
        return UniformReplay(capacity, n_envs, **storage)
    raise ValueError(f"make_replay: kind: expected 'per' or 'uniform', got {kind!r}")
