"""Replay buffers: the segment trees, PER's sampling and weights, the storage against a ground truth."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import chisquare

from fireugv.agent.replay import PrioritizedReplay, UniformReplay, make_replay
from fireugv.agent.segment_tree import MinTree, SumTree

S = 4  # grid side in most tests: the storage does not care
EPS = 1e-6
DATA = Path(__file__).resolve().parent / "data"


def frames(ids, size: int = S) -> tuple[np.ndarray, np.ndarray]:
    """Observations (grid, vector) that spell their id: channel 0 id % 256, channel 1 id // 256,
    vector (id, 0.5)."""
    ids = np.asarray(ids)
    fill = np.ones((len(ids), size, size), np.uint8)
    grid = np.stack([fill * (ids % 256).astype(np.uint8)[:, None, None],
                     fill * (ids // 256 % 256).astype(np.uint8)[:, None, None]], axis=1)  # fmt: skip
    return grid, np.stack([ids, np.full(len(ids), 0.5)], axis=1).astype(np.float32)


def frame_grid(i: int, size: int = S) -> np.ndarray:
    return frames([i], size)[0][0]


class Streams:
    """n_envs sub-envs under Gymnasium NEXT_STEP autoreset; every observation has a unique id.

    The step after an episode end is the autoreset step: its row is added with ``valid`` False
    (and garbage in it), and the sub-env's observation becomes a fresh reset observation.
    """

    def __init__(self, buf, seed: int = 0, size: int = S):
        self.buf, self.size, n = buf, size, buf.n_envs
        self.rng = np.random.default_rng(seed)
        self.obs = np.arange(n)
        self.next_id = n
        self.autoreset = np.zeros(n, bool)
        self.truth: dict[int, tuple] = {}  # obs id -> (action, reward, next id, term, trunc)
        self.added: list[list[int]] = [[] for _ in range(n)]  # per sub-env, oldest first

    def step(self, terminated, truncated) -> None:
        n = len(self.obs)
        nxt = self.next_id + np.arange(n)
        self.next_id += n
        valid = ~self.autoreset
        action = self.rng.integers(0, 5, n)
        reward = self.rng.normal(size=n)
        reward[~valid] = np.nan  # never read
        terminated = np.asarray(terminated, bool) & valid
        truncated = np.asarray(truncated, bool) & valid
        obs, next_obs = frames(self.obs, self.size), frames(nxt, self.size)
        self.buf.add(obs, action, reward, next_obs, terminated, truncated, valid)
        for e in np.flatnonzero(valid):
            entry = (action[e], reward[e], nxt[e], terminated[e], truncated[e])
            self.truth[int(self.obs[e])] = entry
            self.added[e].append(int(self.obs[e]))
        self.autoreset = terminated | truncated
        self.obs = nxt

    def expected(self, s: int, n: int, gamma: float):
        """(n-step return, discount, next id or None) of the transition from obs ``s``, or None
        while its window is incomplete."""
        ret, cur = 0.0, s
        for k in range(n):
            if cur not in self.truth:
                return None
            _, r, nxt, term, trunc = self.truth[cur]
            ret += gamma**k * r
            if term:
                return ret, 0.0, None
            if trunc:
                return ret, gamma ** (k + 1), nxt
            cur = nxt
        return (ret, gamma**n, cur) if cur in self.truth else None

    def sampleable(self, rows: int, n: int, gamma: float) -> set[int]:
        held = [s for ids in self.added for s in ids[-rows:]]
        return {s for s in held if self.expected(s, n, gamma) is not None}


def check_batch(batch, streams: Streams, n: int, gamma: float, size: int = S) -> list[int]:
    """Every sampled row agrees with the ground truth; returns the sampled obs ids."""
    ids = [int(v) for v in batch.vector[:, 0]]
    for i, s in enumerate(ids):
        ret, discount, nxt = streams.expected(s, n, gamma)
        np.testing.assert_array_equal(batch.grid[i], frame_grid(s, size))
        assert batch.action[i] == streams.truth[s][0]
        assert batch.reward[i] == pytest.approx(ret, rel=1e-5, abs=1e-6)
        assert batch.discount[i] == pytest.approx(discount, rel=1e-6)
        if nxt is not None:
            assert batch.next_vector[i, 0] == nxt
            np.testing.assert_array_equal(batch.next_grid[i], frame_grid(nxt, size))
    return ids


def check_all(buf: PrioritizedReplay, streams: Streams) -> None:
    """With equal priorities, a batch of len(buf) draws each sampleable transition exactly once."""
    expected = streams.sampleable(buf.rows, buf.n_step, buf.gamma)
    assert len(buf) == len(expected)
    if expected:
        ids = check_batch(buf.sample(len(buf)), streams, buf.n_step, buf.gamma)
        assert sorted(ids) == sorted(expected)


def terminal_buffer(n: int, cls=PrioritizedReplay, **kw):
    """A buffer of ``n`` one-step episodes (all ready at once); transition i sits in slot i."""
    buf = cls(kw.pop("capacity", n), 1, grid_size=S, **kw)
    for i in range(n):
        buf.add(frames([i]), [0], [float(i)], frames([i + 10_000]), [True], [False])
    return buf


def per_weights(priorities: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """w_i = (N P(i))^-beta / max_j w_j over the buffer, straight from the paper."""
    p = priorities**alpha
    prob = p / p.sum()
    w = (len(p) * prob) ** -beta
    return w / w.max()


# -- segment trees ---------------------------------------------------------------------------

updates = st.lists(
    st.tuples(st.integers(0, 10**6), st.floats(0, 100, allow_nan=False)), min_size=1, max_size=30
)


@settings(max_examples=60, deadline=None)
@given(
    capacity=st.integers(1, 70).filter(lambda c: c & (c - 1)), batches=st.lists(updates, max_size=5)
)
def test_trees_keep_their_invariants(capacity, batches):
    sums, mins = SumTree(capacity), MinTree(capacity)
    leaves, written = np.zeros(capacity), np.zeros(capacity, bool)
    for batch in batches:
        idx = np.array([i % capacity for i, _ in batch])
        values = np.array([v for _, v in batch])
        sums.update(idx, values)
        mins.update(idx, values)
        for i, v in zip(idx, values):  # the last of a repeated index wins
            leaves[i], written[i] = v, True
    for tree, op, neutral in [(sums, np.add, 0.0), (mins, np.minimum, np.inf)]:
        expected = np.where(written, leaves, neutral)  # never written: the neutral element
        nodes, size = tree.nodes, tree.size
        assert size >= capacity and size & (size - 1) == 0
        np.testing.assert_array_equal(nodes[size : size + capacity], expected)
        assert (nodes[size + capacity :] == neutral).all(), "the padding stays neutral"
        parents = np.arange(1, size)
        np.testing.assert_array_equal(
            nodes[parents], op(nodes[2 * parents], nodes[2 * parents + 1])
        )
    assert sums.total() == pytest.approx(math.fsum(leaves), rel=1e-12, abs=1e-12)
    assert mins.min() == (leaves[written].min() if written.any() else np.inf)


@settings(max_examples=60, deadline=None)
@given(
    leaves=st.lists(st.one_of(st.just(0.0), st.floats(1e-3, 10)), min_size=1, max_size=40),
    fractions=st.lists(st.floats(0, 1), min_size=1, max_size=20),
)
def test_find_prefixsum_lands_on_the_leaf_holding_the_prefix(leaves, fractions):
    leaves = np.array(leaves)
    tree = SumTree(len(leaves))
    tree.update(np.arange(len(leaves)), leaves)
    if not leaves.any():
        with pytest.raises(ValueError, match="empty"):
            tree.find_prefixsum(np.array([0.0]))
        return
    prefix = np.array(fractions) * tree.total()
    found = tree.find_prefixsum(prefix)
    assert (leaves[found] > 0).all(), "never a zero (or never-written) leaf"
    before = np.concatenate([[0.0], np.cumsum(leaves)])
    tol = 1e-9 * tree.total()
    assert (before[found] - tol <= prefix).all() and (prefix <= before[found + 1] + tol).all()


def test_round_off_at_the_top_never_returns_an_empty_leaf():
    tree = SumTree(5)  # padded to 8: leaves 5..7 never written
    tree.update(np.arange(5), np.array([1.0, 2.0, 0.0, 3.0, 0.0]))
    total = tree.total()
    top = np.array([total, total * (1 - 1e-12), np.nextafter(total, np.inf), 10 * total])
    np.testing.assert_array_equal(tree.find_prefixsum(top), [3, 3, 3, 3])
    # a prefix on the boundary before zero leaves goes on to the next positive one
    np.testing.assert_array_equal(tree.find_prefixsum(np.array([3.0, 0.0, -1.0])), [3, 0, 0])
    # round-off inside the sums: 0.1 + 0.2 != 0.3
    tree = SumTree(3)
    tree.update(np.arange(3), np.array([0.1, 0.2, 0.0]))
    np.testing.assert_array_equal(tree.find_prefixsum(np.array([0.3, tree.total()])), [1, 1])


# -- prioritized sampling --------------------------------------------------------------------


def test_sampling_frequencies_follow_p_alpha():
    td = np.array([0.1, 0.5, 1.0, 2.0, 3.0, 0.2, 4.0, 0.05])
    buf = terminal_buffer(len(td), alpha=0.6, seed=1)
    buf.update_priorities(np.arange(len(td)), td)
    counts = np.zeros(len(td))
    for _ in range(500):
        np.add.at(counts, buf.sample(16).indices, 1)
    p = (np.abs(td) + EPS) ** 0.6
    expected = p / p.sum()
    assert np.abs(counts / counts.sum() - expected).max() < 0.01
    assert chisquare(counts, expected * counts.sum()).pvalue > 1e-3


def test_weights_are_n_p_to_the_minus_beta_over_their_max():
    td = np.array([0.3, 1.0, 2.0, 0.05, 5.0, 0.7])
    buf = terminal_buffer(len(td), alpha=0.7, beta0=0.4, beta1=1.0, beta_steps=100)
    buf.update_priorities(np.arange(len(td)), td)
    expected = per_weights(np.abs(td) + EPS, alpha=0.7, beta=0.7)  # beta halfway at step 50
    batch = buf.sample(64, step=50)
    np.testing.assert_allclose(batch.weights, expected[batch.indices], rtol=1e-6)
    assert batch.weights.dtype == np.float32 and batch.weights.max() <= 1.0


def test_max_priority_is_tracked_on_the_raw_scale_and_follows_updates():
    buf = terminal_buffer(3, capacity=8, alpha=0.5)
    assert buf.max_priority() == 1.0  # nothing updated yet
    buf.update_priorities(np.array([0]), np.array([-9.0]))
    buf.add(frames([3]), [0], [0.0], frames([4]), [True], [False])
    assert buf.priorities(np.array([3]))[0] == pytest.approx(9.0 + EPS)  # not 1, not 9^alpha
    assert buf._sum.values(np.array([3]))[0] == pytest.approx((9.0 + EPS) ** 0.5)
    # every priority falls below 1: the next newcomer enters at the new maximum, not at 1
    buf.update_priorities(np.arange(4), np.array([0.01, 0.02, 0.01, 0.03]))
    buf.add(frames([5]), [0], [0.0], frames([6]), [True], [False])
    assert buf.priorities(np.array([4]))[0] == pytest.approx(0.03 + EPS)


def test_sampling_is_stratified_one_draw_per_segment():
    buf = terminal_buffer(64)  # equal priorities: segment i holds slots 4i .. 4i + 3
    for _ in range(20):
        np.testing.assert_array_equal(buf.sample(16).indices // 4, np.arange(16))
    # unequal priorities: draw i lies in the i-th sixteenth of the cumulative priority
    rng = np.random.default_rng(0)
    buf.update_priorities(np.arange(64), rng.exponential(size=64))
    p = buf.priorities(np.arange(64)) ** buf.alpha
    upper = np.cumsum(p)
    for _ in range(20):
        idx = buf.sample(16).indices
        segment = p.sum() / 16 * np.arange(17)
        assert (
            (upper[idx] - p[idx] <= segment[1:] + 1e-9) & (upper[idx] >= segment[:-1] - 1e-9)
        ).all()


def test_non_power_of_two_capacity_wraps_and_samples_only_held_slots():
    buf = terminal_buffer(20, capacity=7)
    assert buf.capacity == 7 and len(buf) == 7
    batch = buf.sample(7)
    assert sorted(batch.indices) == list(range(7))
    assert sorted(batch.vector[:, 0]) == list(range(13, 20))
    assert PrioritizedReplay(10, 3, grid_size=S).capacity == 12  # a multiple of n_envs


def test_beta_anneals_linearly_and_never_passes_one():
    buf = terminal_buffer(4, beta0=0.4, beta1=1.0, beta_steps=100)
    assert [buf.beta(s) for s in (0, 50, 100, 10**6)] == pytest.approx([0.4, 0.7, 1.0, 1.0])
    td = np.array([0.5, 1.0, 2.0, 4.0])
    buf.update_priorities(np.arange(4), td)
    batch = buf.sample(32, step=10**6)
    expected = per_weights(td + EPS, alpha=buf.alpha, beta=1.0)
    np.testing.assert_allclose(batch.weights, expected[batch.indices], rtol=1e-6)
    with pytest.raises(ValueError, match="beta1"):
        PrioritizedReplay(8, grid_size=S, beta1=1.2)


def test_weights_use_the_current_minimum_priority():
    buf = terminal_buffer(4, alpha=0.6, beta0=1.0)
    for td in ([1.0, 2.0, 3.0, 4.0], [0.1, 2.0, 3.0, 4.0], [5.0, 2.0, 3.0, 4.0]):
        buf.update_priorities(np.arange(4), np.array(td))
        batch = buf.sample(64)
        expected = per_weights(np.array(td) + EPS, alpha=0.6, beta=1.0)
        np.testing.assert_allclose(batch.weights, expected[batch.indices], rtol=1e-6)
    assert batch.weights[batch.indices == 1] == pytest.approx(1.0)  # slot 1 is now the minimum


def test_uniform_replay_is_the_degenerate_case():
    buf = terminal_buffer(8, cls=UniformReplay, seed=3)
    before = buf.state_dict()
    buf.update_priorities(np.arange(8), np.arange(8.0))  # a no-op
    assert all(np.array_equal(v, before[k]) for k, v in buf.state_dict().items())
    counts = np.zeros(8)
    for _ in range(200):
        batch = buf.sample(32)
        assert (batch.weights == 1.0).all() and batch.weights.dtype == np.float32
        np.add.at(counts, batch.indices, 1)
    assert np.abs(counts / counts.sum() - 1 / 8).max() < 0.02
    assert buf.beta(10**6) == 0.0


# -- storage ---------------------------------------------------------------------------------


def test_episode_ends_terminated_zero_discount_truncated_bootstraps_from_the_final_obs():
    buf = PrioritizedReplay(16, 1, grid_size=S, gamma=0.9)
    streams = Streams(buf)
    ends = [0, 0, 1, 0, 0, 0, 2, 0, 0, 3, 0, 0]  # 1 terminated, 2 truncated, 3 both
    for end in ends:
        streams.step([end & 1 == 1], [end & 2 == 2])
        check_all(buf, streams)
    batch = buf.sample(len(buf))
    for i, s in enumerate(batch.vector[:, 0].astype(int)):
        _, _, nxt, term, trunc = streams.truth[s]
        if term:
            assert batch.discount[i] == 0.0
        elif trunc:
            assert batch.discount[i] == pytest.approx(0.9)
            assert batch.next_vector[i, 0] == nxt  # the final obs, not the reset obs after it
    assert len(buf) == len(ends) - 3 - 1  # 3 autoreset steps, and the newest row waits


def test_newest_row_waits_for_its_next_observation():
    buf = PrioritizedReplay(8, 1, grid_size=S)
    streams = Streams(buf)
    streams.step([False], [False])
    assert len(buf) == 0
    with pytest.raises(ValueError, match="no sampleable transition"):
        buf.sample(4)
    streams.step([False], [False])
    assert len(buf) == 1 and (buf.sample(4).vector[:, 0] == 0).all()


def test_ring_wraparound_never_reads_an_overwritten_row():
    buf = PrioritizedReplay(5, 1, grid_size=S, gamma=0.5)
    streams = Streams(buf, seed=2)
    rng = np.random.default_rng(2)
    for _ in range(40):
        end = rng.random() < 0.2
        streams.step([end], [end and rng.random() < 0.5])
        check_all(buf, streams)
    assert len(buf) >= 3


def test_overwritten_rows_leave_the_trees_and_the_side_table():
    buf = PrioritizedReplay(4, 1, grid_size=S, beta0=1.0)
    streams = Streams(buf)
    for _ in range(4):
        streams.step([False], [False])  # slots 0 .. 2 ready, 3 waits
    buf.update_priorities(np.arange(3), np.array([0.01, 1.0, 1.0]))
    streams.step([False], [False])  # slot 0 overwritten (and waiting), slot 3 ready
    check_all(buf, streams)
    assert buf.max_priority() == pytest.approx(1.0 + EPS)
    np.testing.assert_allclose(buf.sample(8).weights, 1.0)  # the minimum 0.01 left with slot 0
    # truncated episodes come and go: the side table of final observations does not grow
    buf = PrioritizedReplay(6, 1, grid_size=S)
    streams = Streams(buf)
    for i in range(400):
        streams.step([False], [i % 2 == 0])
        if i == 10:
            size = buf.nbytes()
    assert buf.nbytes() == size
    check_all(buf, streams)


def test_a_stale_index_does_not_revive_an_overwritten_slot():
    buf = PrioritizedReplay(3, 1, grid_size=S)
    streams = Streams(buf)
    for _ in range(3):
        streams.step([False], [False])
    stale = buf.sample(4).indices  # slots 0 and 1
    streams.step([False], [False])  # slot 0 now holds the newest row, which waits
    buf.update_priorities(stale, np.full(len(stale), 3.0))
    check_all(buf, streams)
    assert 0 not in buf.sample(16).indices


def test_two_envs_with_autoreset_masks():
    buf = PrioritizedReplay(12, 2, grid_size=S)
    streams = Streams(buf, seed=4)
    rng = np.random.default_rng(4)
    for _ in range(40):
        streams.step(rng.random(2) < 0.15, rng.random(2) < 0.15)
        check_all(buf, streams)
    assert len(streams.added[0]) != len(streams.added[1])  # the cursors went apart


def test_n_step_returns():
    buf = PrioritizedReplay(16, 1, grid_size=S, n_step=3, gamma=0.5)
    for i, r in enumerate([1.0, 2.0, 4.0, 8.0]):
        buf.add(frames([i]), [0], [r], frames([i + 1]), [False], [False])
    assert len(buf) == 1  # rows 1 and 2 still wait for three rewards
    batch = buf.sample(1)
    assert batch.reward[0] == 1 + 0.5 * 2 + 0.25 * 4 and batch.discount[0] == 0.125
    assert batch.next_vector[0, 0] == 3
    # an episode end completes the waiting rows with shorter windows
    buf.add(frames([4]), [0], [16.0], frames([5]), [True], [False])
    batch = buf.sample(len(buf))
    assert sorted(batch.vector[:, 0]) == [0, 1, 2, 3, 4]
    by_id = dict(zip(batch.vector[:, 0].astype(int), zip(batch.reward, batch.discount)))
    assert by_id[3] == (8 + 0.5 * 16, 0.0) and by_id[4] == (16.0, 0.0)
    assert by_id[2] == (4 + 0.5 * 8 + 0.25 * 16, 0.0)


@settings(max_examples=60, deadline=None)
@given(
    n_envs=st.integers(1, 3),
    n_step=st.integers(1, 3),
    extra_rows=st.integers(1, 4),
    ends=st.lists(st.lists(st.integers(0, 9), min_size=3, max_size=3), min_size=1, max_size=30),
)
def test_storage_matches_the_ground_truth_on_random_streams(n_envs, n_step, extra_rows, ends):
    buf = PrioritizedReplay(
        (n_step + extra_rows) * n_envs, n_envs, grid_size=S, n_step=n_step, gamma=0.8
    )
    streams = Streams(buf)
    for codes in ends:  # 7: terminated, 8: truncated, 9: both, else none
        codes = np.array(codes[:n_envs])
        streams.step((codes == 7) | (codes == 9), codes >= 8)
        check_all(buf, streams)


def test_a_gap_in_a_stream_is_refused():
    buf = PrioritizedReplay(8, 2, grid_size=S)
    buf.add(frames([0, 1]), [0, 0], [0.0, 0.0], frames([2, 3]), [False, False], [False, False])
    with pytest.raises(ValueError, match=r"obs\[1\]"):  # sub-env 1 skipped a mid-episode step
        buf.add(frames([2, 9]), [0, 0], [0.0, 0.0], frames([4, 5]), [False, False], [False, False])


@pytest.mark.parametrize("n_step", [1, 3])
def test_cut_ends_the_streams_as_truncations_so_new_episodes_can_start(n_step):
    """A resumed run starts new episodes: ``cut`` closes the held streams, bootstrapping each
    newest transition from the next observation it was given."""
    buf = PrioritizedReplay(16, 2, grid_size=S, gamma=0.5, n_step=n_step)
    buf.add(frames([0, 1]), [0, 0], [1.0, 1.0], frames([2, 3]), [False, False], [False, False])
    buf.add(frames([2, 3]), [0, 0], [1.0, 1.0], frames([4, 5]), [False, False], [False, False])
    before = len(buf)
    buf.cut()
    assert len(buf) == 4 and len(buf) > before  # the waiting rows are sampleable now
    batch = buf.sample(len(buf))
    newest = batch.vector[:, 0] >= 2
    assert np.all(batch.next_vector[newest, 0] == batch.vector[newest, 0] + 2)
    assert np.allclose(batch.discount[newest], 0.5)  # truncated: bootstrapped
    # a different observation may follow now: no gap error
    buf.add(frames([8, 9]), [0, 0], [0.0, 0.0], frames([10, 11]), [False, False], [False, False])


@pytest.mark.parametrize("channels, vector", [(2, 2), (6, 8), (7, 8)])
def test_a_50k_buffer_stores_one_frame_per_transition(channels, vector):
    """The paper's two channels, and the larger observations with coarse channels, fit in under 1.5 GB
    (``np.zeros``: pages are touched only as the buffer fills)."""
    buf = make_replay("per", 50_000, 8, channels=channels, vector=vector)
    frame = channels * 64 * 64 + 4 * vector
    assert 50_000 * frame < buf.nbytes() < 1.02 * 50_000 * frame and buf.nbytes() < 1.5e9


# -- observations of any size ----------------------------------------------------------------


def test_any_channel_count_and_vector_size_round_trip_through_add_sample_save_load(tmp_path):
    C, V = 5, 8

    def obs(ids) -> tuple[np.ndarray, np.ndarray]:
        """Channel c of observation i reads 10 i + c; its vector (i, i + 1/8, ..., i + 7/8)."""
        ids = np.asarray(ids)
        grid = (10 * ids[:, None] + np.arange(C))[..., None, None] * np.ones((S, S))
        return grid.astype(np.uint8), (ids[:, None] + np.arange(V) / 8).astype(np.float32)

    def build():
        return make_replay("per", 32, 2, grid_size=S, channels=C, vector=V, seed=3)

    buf = build()
    for k in range(10):  # the last step truncates both: bootstrapped from the side table
        end = np.full(2, k == 9)
        buf.add(obs([2 * k, 2 * k + 1]), np.array([k % 5, 4]), np.zeros(2), obs([2 * k + 2, 2 * k + 3]),
                np.zeros(2, bool), end)  # fmt: skip
    assert len(buf) == 20
    b = buf.sample(len(buf))
    ids = b.vector[:, 0].astype(int)
    assert sorted(ids) == list(range(20))
    assert b.grid.shape == b.next_grid.shape == (20, C, S, S) and b.grid.dtype == np.uint8
    assert b.vector.shape == b.next_vector.shape == (20, V) and b.vector.dtype == np.float32
    for got, want in ((b.grid, obs(ids)[0]), (b.vector, obs(ids)[1]),
                      (b.next_grid, obs(ids + 2)[0]), (b.next_vector, obs(ids + 2)[1])):  # fmt: skip
        np.testing.assert_array_equal(got, want)
    assert 20 * C * S * S < buf.nbytes()
    buf.save(tmp_path / "r.npz")
    again = build()
    again.load(tmp_path / "r.npz")
    a, b = buf.sample(8, step=5), again.sample(8, step=5)
    for name in vars(a):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    with pytest.raises(ValueError, match=r"channels: expected 2 grid channels .* got 5"):
        make_replay("per", 32, 2, grid_size=S, vector=V, seed=3).load(tmp_path / "r.npz")
    with pytest.raises(ValueError, match=r"vector: expected 2 vector inputs .* got 8"):
        make_replay("per", 32, 2, grid_size=S, channels=C, seed=3).load(tmp_path / "r.npz")
    with pytest.raises(ValueError, match=r"obs grid: expected shape \(2, 5, 4, 4\)"):
        build().add(frames([0, 1]), np.zeros(2, int), np.zeros(2), frames([2, 3]),
                    np.zeros(2, bool), np.zeros(2, bool))  # fmt: skip


OLD_ENDS = [(0, 0), (0, 0), (2, 0), (0, 1), (0, 0), (0, 0), (0, 2), (0, 0), (1, 0), (0, 0),
            (0, 0), (2, 2), (0, 0), (0, 0)]  # fmt: skip
"""per step and sub-env: 1 terminated, 2 truncated (the stream of ``replay_velocity_key.npz``)"""


def old_stream(buf) -> None:
    """The transitions ``tests/data/replay_velocity_key.npz`` holds, added to ``buf``."""
    ids, nxt_id, autoreset = np.arange(2), 2, np.zeros(2, bool)
    for k, codes in enumerate(OLD_ENDS):
        codes, valid = np.array(codes), ~autoreset
        term, trunc = (codes == 1) & valid, (codes == 2) & valid
        nxt = nxt_id + np.arange(2)
        nxt_id += 2
        buf.add(frames(ids), np.array([k % 5, (k + 2) % 5]), np.array([k, -k], float), frames(nxt),
                term, trunc, valid)  # fmt: skip
        autoreset, ids = term | trunc, nxt
    buf.update_priorities(np.arange(8), np.arange(8) * 0.5 + 0.1)


def test_a_replay_saved_before_the_observation_was_configurable_loads_into_the_default_one():
    """``replay_velocity_key.npz`` was written by ``replay.py`` of commit 836da76 (``old_stream``
    through its dict ``add``: ``velocity``, ``finals_velocity`` and ``last_velocity`` arrays, no
    ``channels`` or ``vector`` in its config). It loads into a buffer of the default observation
    as the same stream added now, and samples what the old buffer sampled."""
    old = make_replay("per", 20, 2, grid_size=S, n_step=2, gamma=0.9, seed=7)
    old.load(DATA / "replay_velocity_key.npz")
    now = make_replay("per", 20, 2, grid_size=S, n_step=2, gamma=0.9, seed=7)
    old_stream(now)
    theirs, ours = old.state_dict(), now.state_dict()
    assert sorted(theirs) == sorted(ours) and "vector" in ours and "velocity" not in ours
    for k in ours:
        np.testing.assert_array_equal(theirs[k], ours[k], err_msg=k)
    b = old.sample(6, step=3)  # what the old buffer sampled after saving
    assert b.vector[:, 0].tolist() == [3, 8, 10, 11, 17, 23]
    assert b.next_vector[:, 0].tolist() == [7, 12, 14, 15, 21, 25]
    np.testing.assert_array_equal(b.grid, frames(b.vector[:, 0].astype(int))[0])
    with pytest.raises(ValueError, match=r"channels: expected 6 grid channels .* got 2"):
        make_replay("per", 20, 2, grid_size=S, n_step=2, gamma=0.9, seed=7, channels=6).load(
            DATA / "replay_velocity_key.npz"
        )


# -- interface -------------------------------------------------------------------------------


def test_batch_shapes_and_dtypes():
    buf = make_replay("uniform", 16, 2)  # the 64 x 64 grids of the env
    streams = Streams(buf, size=64)
    for _ in range(3):
        streams.step([False, False], [False, False])
    b = buf.sample(5)
    assert b.grid.shape == b.next_grid.shape == (5, 2, 64, 64) and b.grid.dtype == np.uint8
    assert b.vector.shape == b.next_vector.shape == (5, 2) and b.vector.dtype == np.float32
    vectors = {"action": np.int64, "reward": np.float32, "discount": np.float32}
    for name, dtype in {**vectors, "weights": np.float32, "indices": np.int64}.items():
        assert getattr(b, name).shape == (5,) and getattr(b, name).dtype == dtype
    check_batch(b, streams, n=1, gamma=buf.gamma, size=64)


def bad(**change):
    args = {
        "obs": frames([0, 1]),
        "action": np.array([0, 1]),
        "reward": np.array([0.0, 1.0]),
        "next_obs": frames([2, 3]),
        "terminated": np.array([False, False]),
        "truncated": np.array([False, False]),
    }
    return {**args, **change}


@pytest.mark.parametrize(
    "args, match",
    [
        (
            bad(obs=(np.zeros((2, 2, 5, 5), np.uint8), frames([0, 1])[1])),
            r"obs grid: expected shape \(2, 2, 4, 4\) uint8, got \(2, 2, 5, 5\)",
        ),
        (bad(obs=(np.zeros((2, 2, S, S)), frames([0, 1])[1])), r"obs grid.*uint8.*float64"),
        (
            bad(obs=(np.zeros((2, 3, S, S), np.uint8), frames([0, 1])[1])),
            r"obs grid.*\(2, 3, 4, 4\)",
        ),
        (
            bad(next_obs=(frames([2, 3])[0], np.zeros((2, 3), np.float32))),
            r"next_obs vector.*\(2, 2\)",
        ),
        (bad(next_obs={"grid": frames([2, 3])[0]}), r"next_obs: expected a \(grid, vector\) pair"),
        (
            bad(obs=(frames([0, 1])[0], np.full((2, 2), np.nan, np.float32))),
            "obs vector: expected finite",
        ),
        (bad(reward=np.array([0.0, np.nan])), "reward: expected finite"),
        (bad(action=np.array([0.0, 1.0])), "action: expected shape"),
        (bad(terminated=np.array([0, 1])), "terminated: expected shape .* bool"),
        (bad(truncated=np.array([False])), r"truncated: expected shape \(2,\)"),
    ],
)
def test_bad_input_raises_with_the_field(args, match):
    with pytest.raises(ValueError, match=match):
        PrioritizedReplay(8, 2, grid_size=S).add(**args)


def test_bad_sampling_and_priorities_raise():
    buf = terminal_buffer(4)
    with pytest.raises(ValueError, match="batch_size"):
        buf.sample(0)
    with pytest.raises(ValueError, match="td_errors: expected finite"):
        buf.update_priorities(np.array([0]), np.array([np.nan]))
    with pytest.raises(ValueError, match="kind"):
        make_replay("rank", 8)
    with pytest.raises(ValueError, match="capacity"):
        PrioritizedReplay(4, 2, n_step=2)


@pytest.mark.parametrize("kind", ["per", "uniform"])
def test_checkpoint_round_trip_resumes_sampling_identically(kind, tmp_path):
    def build():
        return make_replay(kind, 20, 2, grid_size=S, n_step=2, seed=7)

    buf = build()
    streams = Streams(buf, seed=5)
    rng = np.random.default_rng(5)
    for _ in range(15):
        streams.step(rng.random(2) < 0.2, rng.random(2) < 0.2)
    batch = buf.sample(8, step=3)
    buf.update_priorities(batch.indices, rng.normal(size=8))
    buf.save(tmp_path / "replay.npz")
    assert not (tmp_path / "replay.npz.tmp").exists()
    restored = build()
    restored.load(tmp_path / "replay.npz")
    twin = copy.deepcopy(streams)
    twin.buf = restored
    for _ in range(5):  # sample, update, add: both stay in step
        a, b = buf.sample(8, step=9), restored.sample(8, step=9)
        for name in vars(a):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
        td = rng.normal(size=8)
        buf.update_priorities(a.indices, td)
        restored.update_priorities(b.indices, td)
        ends = rng.random(2) < 0.3
        streams.step(ends, ~ends)
        twin.step(ends, ~ends)
    with pytest.raises(ValueError, match="n_step"):
        make_replay(kind, 20, 2, grid_size=S, seed=7).load(tmp_path / "replay.npz")


def test_demo_flags_are_stored_sampled_checkpointed_and_optional_in_old_states(tmp_path):
    """``add(..., demo=)`` marks a demonstrator's rows; batches carry the flag with their rows; a
    saved buffer keeps it, and a state saved before the flag existed loads as all False."""
    buf = make_replay("uniform", 64, 2, grid_size=S, seed=1)
    rng = np.random.default_rng(0)
    obs = (rng.integers(0, 256, (2, 2, S, S), dtype=np.uint8), np.zeros((2, 2), np.float32))
    for i in range(20):
        nxt = (obs[0].copy(), np.full((2, 2), float(i + 1), np.float32))
        act = np.array([i % 5, (i + 1) % 5])
        buf.add(obs, act, np.zeros(2), nxt, np.zeros(2, bool), np.zeros(2, bool),
                demo=np.array([True, False]))  # fmt: skip
        obs = nxt
    b = buf.sample(64)
    # sub-env 0 was the demonstrator: slots are t * n_envs + e
    env0 = b.indices % 2 == 0
    assert b.demo.dtype == bool and (b.demo == env0).all() and b.demo.any() and (~b.demo).any()
    assert buf.stored_demo().sum() == len(buf) // 2
    buf.save(tmp_path / "r.npz")
    again = make_replay("uniform", 64, 2, grid_size=S, seed=1)
    again.load(tmp_path / "r.npz")
    assert (again.stored_demo() == buf.stored_demo()).all()
    state = {k: v for k, v in buf.state_dict().items() if k != "demo"}
    old = make_replay("uniform", 64, 2, grid_size=S, seed=1)
    old.load_state_dict(state)
    assert len(old) == len(buf) and not old.stored_demo().any()
    with pytest.raises(ValueError, match="demo"):
        buf.add(obs, np.zeros(2, int), np.zeros(2), obs, np.zeros(2, bool), np.zeros(2, bool),
                demo=np.array([True]))  # fmt: skip
