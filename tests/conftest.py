"""Shared fixtures: small constructed maps with known geometry."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from fireugv.sim.mapfile import parse_map

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).resolve().parents[1]


def corridor(**layers) -> dict:
    """A 10 m x 3 m closed corridor (inner faces at x = 0.075 / 9.925, y = 0.075 / 2.925)."""
    data = {
        "name": "corridor_test",
        "walls": [
            {"from": [0, 0], "to": [10, 0]},
            {"from": [10, 0], "to": [10, 3]},
            {"from": [10, 3], "to": [0, 3]},
            {"from": [0, 3], "to": [0, 0]},
        ],
        "spawn_zones": [{"center": [1.5, 1.5], "size": [1.0, 1.0]}],
        "fire_zones": [{"center": [8.0, 1.5], "size": [1.0, 1.0]}],
        "smoke": {"emission": 0.0},
    }
    data.update(copy.deepcopy(layers))
    return data


def make_map(data: dict, name: str = "test.yaml", base_dir: Path = DATA):
    return parse_map(data, name, base_dir=base_dir)


@pytest.fixture
def corridor_map():
    return make_map(corridor())
