"""Map loading and validation: every bad input fails at load naming the file and the field."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
import yaml
from conftest import DATA, corridor, make_map

from fireugv.errors import MapError
from fireugv.sim.mapfile import load_map
from fireugv.sim.walls import merge_cells


def fails(data, field, words, name="bad.yaml", base_dir=DATA):
    with pytest.raises(MapError) as exc:
        make_map(data, name, base_dir)
    msg = str(exc.value)
    assert msg.startswith(name), msg
    assert field in msg, msg
    for w in words:
        assert w in msg, msg
    return msg


def test_wall_map_loads_with_layers():
    m = load_map(DATA / "box_room.yaml")
    assert m.geometry == "walls"
    assert len(m.doors) == 1 and len(m.carts) == 1 and len(m.heat_sources) == 1
    assert m.fire_count == (1, 2)
    # the corridor centre is free, the middle wall is occupied
    (r, c), _ = m.grid.world_to_cell(np.array([2.0, 3.0]))
    assert m.free[r, c] and not m.occupancy[r, c]
    (r, c), _ = m.grid.world_to_cell(np.array([5.0, 3.0]))
    assert m.occupancy[r, c]
    assert m.spawn_mask.any() and m.fire_masks[0].any()
    with pytest.raises(ValueError):
        m.occupancy[0, 0] = True  # read-only


def test_missing_file():
    with pytest.raises(MapError, match="nope.yaml: file not found"):
        load_map(DATA / "nope.yaml")


def test_not_yaml(tmp_path):
    p = tmp_path / "x.yaml"
    p.write_text("walls: [unclosed")
    with pytest.raises(MapError, match="not valid YAML"):
        load_map(p)


def test_missing_image(tmp_path):
    fails(
        {"image": "gone.pgm", "resolution": 0.05, "origin": [0, 0, 0]},
        "image",
        ["not found", "gone.pgm"],
    )


def _write_pgm(path, img):
    cv2.imwrite(str(path), img)
    return path


def _floor_plan(n=200, wall=4):
    """A ROS-style image: white free, black walls, one room split by a wall with a gap."""
    img = np.full((n, n), 254, np.uint8)
    img[:wall], img[-wall:], img[:, :wall], img[:, -wall:] = 0, 0, 0, 0
    img[:, n // 2 : n // 2 + wall] = 0
    img[n // 2 : n // 2 + 30, n // 2 : n // 2 + wall] = 254  # doorway
    return img


@pytest.mark.parametrize("res", [0, -0.05, 5.0, "fine", None])
def test_wrong_resolution(tmp_path, res):
    _write_pgm(tmp_path / "m.pgm", _floor_plan())
    data = {"image": "m.pgm", "origin": [0, 0, 0]}
    if res is not None:
        data["resolution"] = res
    fails(data, "resolution", ["expected"], base_dir=tmp_path)


def test_unknown_keys():
    fails(corridor(colour="red"), "colour", ["unknown key"])
    data = corridor()
    data["fire_zones"][0]["heat"] = 3
    fails(data, "fire_zones[0].heat", ["unknown key"])


def test_negative_sizes():
    fails(
        corridor(spawn_zones=[{"center": [1, 1], "size": [-1, 1]}]), "spawn_zones[0].size", ["> 0"]
    )
    fails(corridor(doors=[{"center": [5, 1.5], "width": -0.8}]), "doors[0].width", ["> 0", "-0.8"])
    fails(
        corridor(carts=[{"path": [[2, 1.5], [6, 1.5]], "size": [0.8, -0.5]}]),
        "carts[0].size",
        ["> 0"],
    )


def test_zone_outside_map():
    fails(
        corridor(fire_zones=[{"center": [12, 1.5], "size": [1, 1]}]),
        "fire_zones[0]",
        ["inside the map"],
    )
    fails(
        corridor(heat_sources=[{"center": [5, -3], "size": [1, 0.2]}]),
        "heat_sources[0]",
        ["inside the map"],
    )


def test_spawn_zone_inside_wall():
    data = corridor(walls=corridor()["walls"] + [{"center": [5, 1.5], "size": [2.0, 2.9]}])
    data["spawn_zones"] = [{"center": [5, 1.5], "size": [1.0, 1.0]}]
    fails(data, "spawn_zones[0]", ["inside a wall"])


def test_fire_zone_unreachable():
    # a full-height wall at x = 5 cuts the corridor: the fire zone at x = 8 cannot be reached
    data = corridor(walls=corridor()["walls"] + [{"from": [5, 0], "to": [5, 3]}])
    fails(data, "fire_zones[0]", ["unreachable"])
    # a closed door in a gap blocks as well; an opening door does not
    walls = corridor()["walls"] + [
        {"from": [5, 0], "to": [5, 1.0]},
        {"from": [5, 2.0], "to": [5, 3]},
    ]
    door = {"center": [5, 1.5], "yaw": 1.5708, "width": 0.9}
    fails(
        corridor(walls=walls, doors=[dict(door, mode="closed")]), "fire_zones[0]", ["unreachable"]
    )
    assert make_map(corridor(walls=walls, doors=[door])).fire_masks[0].any()


def test_cart_through_wall_and_bad_counts():
    fails(corridor(carts=[{"path": [[2, 1.5], [2, 5]]}]), "carts[0].path", ["inside the map"])
    fails(corridor(carts=[{"path": [[2, 0.2], [6, 0.2]]}]), "carts[0].path", ["through a wall"])
    fails(corridor(fire_count=[3, 1]), "fire_count", ["low <= high"])
    fails(
        corridor(doors=[{"center": [5, 1.5], "kind": "revolving"}]),
        "doors[0].kind",
        ["slide, hinge"],
    )
    fails(corridor(fire_zones=[{"center": [8, 1.5], "size": [1, 1], "intensity": [0.5, 2.0]}]),
          "fire_zones[0].intensity", ["<= 1"])  # fmt: skip


def test_no_geometry_or_both():
    fails({"name": "x"}, "image", ["exactly one geometry"])
    fails({"walls": [{"center": [0, 0], "size": [1, float("nan")]}]}, "walls[0].size", ["finite"])


def test_bare_ros_map_loads_with_defaults(tmp_path):
    """A map_server YAML with no semantic layers is a world: zones default to the largest free region."""
    img = _floor_plan(400)
    img[100:140, 40:80] = 0  # a pillar
    img[10:30, 10:30] = 205  # an unknown patch (ROS grey) becomes wall
    _write_pgm(tmp_path / "plan.pgm", img)
    (tmp_path / "plan.yaml").write_text(yaml.safe_dump({
        "image": "plan.pgm", "resolution": 0.05, "origin": [-2.0, -1.0, 0.0], "negate": 0,
        "occupied_thresh": 0.65, "free_thresh": 0.196,
    }))  # fmt: skip
    m = load_map(tmp_path / "plan.yaml")
    assert m.geometry == "image"
    assert m.grid.extent == pytest.approx((-2.0, 18.0, -1.0, 19.0))
    # image row 0 is the top: the pillar at image rows 100-140 lies at y = 19 - 5..7 m
    (r, c), _ = m.grid.world_to_cell(np.array([-2.0 + 3.0, 19.0 - 6.0]))
    assert m.occupancy[r, c]
    (r, c), _ = m.grid.world_to_cell(np.array([-2.0 + 1.0, 19.0 - 1.0]))
    assert m.occupancy[r, c], "unknown (grey) pixels are walls by default"
    assert len(m.walls) < 30, "walls merge into few boxes"
    assert m.spawn_mask.sum() > 0.5 * m.free.sum()
    assert len(m.fire_masks) == 1 and (m.fire_masks[0] & ~m.free).sum() == 0


def test_merge_cells_exact_and_few_on_large_plan():
    """A 1000x1000 floor plan becomes an exact cover of few boxes."""
    img = np.zeros((1000, 1000), bool)
    img[:8], img[-8:], img[:, :8], img[:, -8:] = True, True, True, True
    for k in range(100, 1000, 150):
        img[k : k + 6, :700] = True
        img[:, k : k + 6] = True
    img[300:340, 400:480] = True
    rects = merge_cells(img)
    cover = np.zeros(img.shape, np.int32)
    for r0, c0, r1, c1 in rects:
        cover[r0:r1, c0:c1] += 1
    assert (cover == img).all(), "exact cover without overlap"
    assert len(rects) < 400


GAP_WALLS = corridor()["walls"] + [
    {"from": [5, 0], "to": [5, 1.0]},
    {"from": [5, 2.0], "to": [5, 3]},
]


def test_doors_must_close_a_gap_of_their_width():
    ok = {"center": [5, 1.5], "yaw": 1.5708, "width": 0.9}
    assert make_map(corridor(walls=GAP_WALLS, doors=[ok])).doors[0].width == 0.9
    fails(
        corridor(walls=GAP_WALLS, doors=[dict(ok, center=[3, 1.5])]),
        "doors[0].width",
        ["walls at both ends"],
    )
    fails(
        corridor(walls=GAP_WALLS, doors=[dict(ok, center=[5, 0.6])]),
        "doors[0].center",
        ["overlaps a wall"],
    )
    # a slide door needs its pocket on +yaw; a hinge door needs floor to swing over
    walls = corridor()["walls"] + [
        {"from": [5, 0], "to": [5, 1.0]},
        {"from": [5, 2.0], "to": [5, 2.2]},
    ]
    fails(corridor(walls=walls, doors=[dict(ok, width=0.85)]), "doors[0].yaw", ["wall pocket"])
    assert make_map(corridor(walls=GAP_WALLS, doors=[dict(ok, kind="hinge")]))
    cramped = corridor(
        walls=GAP_WALLS + [{"from": [3.5, 1.0], "to": [4.5, 1.0]}], doors=[dict(ok, kind="hinge")]
    )
    fails(cramped, "doors[0].yaw", ["swing"])


def test_ros_fields_checked(tmp_path):
    _write_pgm(tmp_path / "m.pgm", _floor_plan())
    base = {"image": "m.pgm", "resolution": 0.05, "origin": [0, 0, 0]}
    fails(dict(base, origin=[0, 0, 0.3]), "origin", ["yaw 0"], base_dir=tmp_path)
    fails(dict(base, negate=2), "negate", ["0 or 1"], base_dir=tmp_path)
    fails(dict(base, free_thresh=0.7), "free_thresh", ["< occupied_thresh"], base_dir=tmp_path)
    fails(corridor(negate=0), "negate", ["only for `image` maps"])
    fails(corridor(bounds=[0, 0, 5, 3]), "bounds", ["outside the bounds"])


def test_ros_modes_unknown_pixels(tmp_path):
    img = _floor_plan()
    img[20:60, 20:60] = 205  # trinary unknown (occupancy 0.2 .. 0.65)
    _write_pgm(tmp_path / "m.pgm", img)
    base = {"image": "m.pgm", "resolution": 0.05, "origin": [0, 0, 0]}
    (r, c), _ = make_map(base, base_dir=tmp_path).grid.world_to_cell(np.array([2.0, 10.0 - 2.0]))
    assert make_map(base, base_dir=tmp_path).occupancy[r, c], "trinary: unknown is wall"
    assert not make_map(dict(base, unknown="free"), base_dir=tmp_path).occupancy[r, c]
    assert not make_map(dict(base, mode="scale"), base_dir=tmp_path).occupancy[r, c], (
        "scale: intermediate, not unknown"
    )
    raw = np.where(_floor_plan() == 0, 100, 0).astype(np.uint8)
    raw[20:60, 20:60] = 255  # raw: > 100 is unknown
    _write_pgm(tmp_path / "raw.pgm", raw)
    m = make_map(dict(base, image="raw.pgm", mode="raw"), base_dir=tmp_path)
    assert m.occupancy[r, c] and m.occupancy[0, 0] and not m.occupancy[100, 50]
