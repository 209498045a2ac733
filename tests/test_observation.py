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
