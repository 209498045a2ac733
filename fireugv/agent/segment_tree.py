"""Segment trees over a fixed number of leaves: the sum, min and max trees of prioritized replay.

A ``SumTree`` holds the priorities ``p_i^alpha`` and finds, in O(log N), the leaf whose
cumulative-priority interval holds a value (proportional sampling, Schaul et al., "Prioritized
Experience Replay", ICLR 2016); a ``MinTree`` gives the smallest priority (the largest
importance weight, which normalises the others); a ``MaxTree`` the largest, at which new
transitions enter. Updates take a batch of leaves at once, vectorized over the tree's levels.
"""

from __future__ import annotations

import numpy as np


class SegmentTree:
    """Complete binary tree over ``capacity`` leaves (padded to a power of two) under ``_op``.

    ``nodes[1]`` is the root, ``nodes[2k]`` and ``nodes[2k + 1]`` are the children of node ``k``,
    and ``nodes[size + i]`` is leaf ``i``. Leaves never written hold the op's neutral element.
    """

    _op: np.ufunc
    _neutral: float

    def __init__(self, capacity: int):
        if capacity < 1:
            raise ValueError(f"{type(self).__name__}: capacity: expected >= 1, got {capacity}")
        self.capacity = int(capacity)
        self.size = 1 << (self.capacity - 1).bit_length()
        self.depth = self.size.bit_length() - 1
        self._nodes = np.full(2 * self.size, self._neutral, dtype=np.float64)

    @property
    def nodes(self) -> np.ndarray:
        """(2 * size,) float64 read-only view of every node (index 0 unused)."""
        view = self._nodes.view()
        view.flags.writeable = False
        return view

    def update(self, idx: np.ndarray, values: np.ndarray) -> None:
        """Set leaves ``idx`` (int, (k,)) to ``values`` ((k,)); a repeated index keeps its last."""
        idx, values = self._check(idx, values)
        node = idx + self.size
        self._nodes[node] = values
        for _ in range(self.depth):
            node = node // 2  # repeated parents are recomputed twice from the same children
            self._nodes[node] = self._op(self._nodes[2 * node], self._nodes[2 * node + 1])

    def clear(self, idx: np.ndarray) -> None:
        """Return leaves ``idx`` to the neutral element (as if never written)."""
        idx = np.asarray(idx, dtype=np.int64)
        self.update(idx, np.full(idx.shape, self._neutral))

    def values(self, idx: np.ndarray) -> np.ndarray:
        """Leaf values at ``idx`` (float64, same shape)."""
        return self._nodes[self.size + np.asarray(idx, dtype=np.int64)]

    def load(self, nodes: np.ndarray) -> None:
        if nodes.shape != self._nodes.shape:
            raise ValueError(
                f"{type(self).__name__}.load: expected {self._nodes.shape} nodes, got {nodes.shape}"
            )
        self._nodes[:] = nodes

    def _check(self, idx: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        idx = np.asarray(idx).ravel()
        values = np.asarray(values, dtype=np.float64).ravel()
        name = type(self).__name__
        if idx.size and not np.issubdtype(idx.dtype, np.integer):
            raise ValueError(f"{name}.update: idx: expected integers, got {idx.dtype}")
        if idx.shape != values.shape:
            raise ValueError(f"{name}.update: {idx.size} indices but {values.size} values")
        if idx.size and (idx.min() < 0 or idx.max() >= self.capacity):
            raise ValueError(f"{name}.update: idx: expected in [0, {self.capacity}), got {idx}")
        if np.isnan(values).any():
            raise ValueError(f"{name}.update: values: expected no NaN, got {values}")
        last, first_reversed = np.unique(idx[::-1].astype(np.int64), return_index=True)
        return last, values[::-1][first_reversed]


class SumTree(SegmentTree):
    """Sums of non-negative leaf values; finds the leaf holding a cumulative sum in O(log N)."""

    _op = np.add
    _neutral = 0.0

    def update(self, idx: np.ndarray, values: np.ndarray) -> None:
        values = np.asarray(values, dtype=np.float64)
        if not np.all(np.isfinite(values) & (values >= 0)):
            raise ValueError(f"SumTree.update: values: expected finite and >= 0, got {values}")
        super().update(idx, values)

    def total(self) -> float:
        """Sum of all leaves."""
        return float(self._nodes[1])

    def find_prefixsum(self, prefix: np.ndarray) -> np.ndarray:
        """Leaves ``i`` with ``sum_{j<i} v_j <= prefix < sum_{j<=i} v_j`` (int64, shape of prefix).

        The descent goes right only into a subtree of positive sum, so round-off (a prefix at or
        above the total, or on the boundary before a zero leaf) still ends on a positive leaf: at
        or above the total, the last positive one.
        """
        if not self._nodes[1] > 0:
            raise ValueError("SumTree.find_prefixsum: the tree is empty (total 0)")
        prefix = np.maximum(np.asarray(prefix, dtype=np.float64), 0.0)
        node = np.ones(prefix.shape, dtype=np.int64)
        for _ in range(self.depth):
            left = 2 * node
            left_sum = self._nodes[left]
            right = (prefix >= left_sum) & (self._nodes[left + 1] > 0)
            prefix = np.where(right, prefix - left_sum, prefix)
            node = left + right
        return node - self.size


class MinTree(SegmentTree):
    """Minimum over the written leaves (+inf where none)."""

    _op = np.minimum
    _neutral = np.inf

    def min(self) -> float:
        return float(self._nodes[1])


class MaxTree(SegmentTree):
    """Maximum over the written leaves (-inf where none)."""

    _op = np.maximum
    _neutral = -np.inf

    def max(self) -> float:
        return float(self._nodes[1])
