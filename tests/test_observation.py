"""The egocentric observation: heading-up crops, remembered heat on the border, determinism."""

from __future__ import annotations

import math

import numpy as np

from fireugv.config import ObservationConfig
from fireugv.geometry import Pose2
from fireugv.grid import GridSpec
from fireugv.observation import UNKNOWN, ObservationBuilder

SPEC = GridSpec(-20.0, -20.0, 0.1, 400, 400)
XS, YS = SPEC.cell_centers()


def grids(wall_x=None, heat_xy=None):
    occ = np.full(SPEC.shape, UNKNOWN, np.uint8)
    heat = np.zeros(SPEC.shape, np.uint8)
    if wall_x is not None:
        occ[:, (XS > wall_x - 0.1) & (XS < wall_x + 0.1)] = 255
    if heat_xy is not None:
        m = np.hypot(XS[None, :] - heat_xy[0], YS[:, None] - heat_xy[1]) < 0.25
        heat[m] = 255
    return occ, heat


def test_crop_is_heading_up_and_rotates_with_the_robot():
    b = ObservationBuilder(ObservationConfig())
    n = b.cfg.size
    occ, heat = grids(wall_x=2.0)
    o = b.build(occ, heat, SPEC, Pose2(0.0, 0.0, 0.0), (0.5, 0.1))
    rows, cols = np.nonzero(o.occupancy > 200)
    assert rows.max() < n // 2 and abs(rows.mean() - (n / 2 - 2.0 / b.cfg.cell)) < 1.5, (
        "wall ahead at the top"
    )
    assert cols.min() == 0 and cols.max() == n - 1
    # facing +y the same wall is on the right
    o = b.build(occ, heat, SPEC, Pose2(0.0, 0.0, math.pi / 2), (0.5, 0.1))
    rows, cols = np.nonzero(o.occupancy > 200)
    assert cols.min() > n // 2 and rows.min() == 0 and rows.max() == n - 1
    # facing -x it is behind, at the bottom
    o = b.build(occ, heat, SPEC, Pose2(0.0, 0.0, math.pi), (0.5, 0.1))
    assert np.nonzero(o.occupancy > 200)[0].min() > n // 2
    assert (
        o.occupancy.dtype == np.uint8 and o.heat.dtype == np.uint8 and o.occupancy.shape == (n, n)
    )
    np.testing.assert_array_equal(o.velocity, np.float32([0.5, 0.1]))


def test_heat_inside_window_at_its_place_and_outside_on_the_border():
    b = ObservationBuilder(ObservationConfig())
    n = b.cfg.size
    occ, heat = grids(heat_xy=(0.0, 2.0))  # 2 m to the left
    o = b.build(occ, heat, SPEC, Pose2(0.0, 0.0, 0.0), (0.0, 0.0))
    r, c = np.unravel_index(np.argmax(o.heat), o.heat.shape)
    assert abs(r - n / 2) < 2 and abs(c - (n / 2 - 2.0 / b.cfg.cell)) < 2
    # a remembered fire 12 m behind the robot (outside the 8 m window) shows on the bottom border
    occ, heat = grids(heat_xy=(-12.0, 0.0))
    o = b.build(occ, heat, SPEC, Pose2(0.0, 0.0, 0.0), (0.0, 0.0))
    rows, cols = np.nonzero(o.heat)
    assert len(rows) and (rows == n - 1).all() and abs(cols.mean() - n / 2) < 2
    # ... and moves along the border as the robot turns: facing -y, the fire at -x is on the right
    o = b.build(occ, heat, SPEC, Pose2(0.0, 0.0, -math.pi / 2), (0.0, 0.0))
    rows, cols = np.nonzero(o.heat)
    assert (cols == n - 1).all() and abs(rows.mean() - n / 2) < 2
    # without border projection it is simply gone
    off = ObservationBuilder(ObservationConfig(border_heat=False))
    assert not off.build(occ, heat, SPEC, Pose2(0.0, 0.0, 0.0), (0.0, 0.0)).heat.any()


def test_deterministic():
    b = ObservationBuilder(ObservationConfig())
    occ, heat = grids(wall_x=1.5, heat_xy=(-9.0, 3.0))
    a = b.build(occ, heat, SPEC, Pose2(0.3, -0.2, 0.7), (0.2, -0.3))
    c = b.build(occ, heat, SPEC, Pose2(0.3, -0.2, 0.7), (0.2, -0.3))
    np.testing.assert_array_equal(a.occupancy, c.occupancy)
    np.testing.assert_array_equal(a.heat, c.heat)


def test_heat_crop_max_keeps_a_lone_hot_cell_at_full_heat_at_any_pose():
    import dataclasses

    import pytest

    from fireugv.errors import ConfigError

    linear = ObservationBuilder(ObservationConfig())
    peak = ObservationBuilder(dataclasses.replace(ObservationConfig(), heat_crop="max"))
    occ = np.full(SPEC.shape, UNKNOWN, np.uint8)
    rng = np.random.default_rng(0)
    lows = []
    for _ in range(40):
        heat = np.zeros(SPEC.shape, np.uint8)
        row, col = rng.integers(180, 220, size=2)  # one 0.1 m cell within 2 m of the robot
        heat[row, col] = 200
        pose = Pose2(*rng.uniform(-0.3, 0.3, size=2), rng.uniform(-math.pi, math.pi))
        a = linear.build(occ, heat, SPEC, pose, (0.0, 0.0)).heat
        b = peak.build(occ, heat, SPEC, pose, (0.0, 0.0)).heat
        lows.append(a.max())
        assert b.max() == 200, "the hot cell at full heat in at least one pixel"
        assert (b >= 150).sum() >= (a >= 150).sum() and (b > 0).sum() <= 16
        assert heat.sum() == 200, "the belief grid itself is left alone"
    assert min(lows) < 150, "bilinear pixels do average a lone cell below A*'s threshold"
    with pytest.raises(ConfigError, match="env.observation.heat_crop: 'mean' is not one of"):
        ObservationBuilder(dataclasses.replace(ObservationConfig(), heat_crop="mean"))
