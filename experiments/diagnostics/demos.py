"""The A* demonstrations a training run's replay checkpoint holds, for the probes that compare a
policy with them (``demo_agreement.py``, ``bc_probe.py``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def saved_demonstrations(path: str | Path) -> list[dict[str, np.ndarray]]:
    """The sampleable demonstration transitions of a replay written by ``save``, per sub-env stream,
    oldest first: dicts of ``grid`` [n, C, S, S] uint8, ``vector`` [n, V] (the run's
    ``env.observation`` channels and vector inputs) and ``action`` [n]. A replay written before the
    observation was configurable holds ``velocity`` where the vector is."""
    with np.load(path, allow_pickle=False) as z:
        ready, demo, cursor = z["ready"], z["demo"], z["cursor"]
        grid, action = z["grid"], z["action"]
        vector = z["vector"] if "vector" in z.files else z["velocity"]
    rows, streams = ready.shape  # the filled rows: in a ring not yet full, cursor == rows
    out = []
    for e in range(streams):
        order = (np.arange(rows) + cursor[e]) % rows  # from the next row to write: the oldest
        idx = order[ready[order, e] & demo[order, e]]
        out.append({"grid": grid[idx, e], "vector": vector[idx, e], "action": action[idx, e]})
    return out
