"""The procedural layout generator, the shipped map sets, and the topology that tells them apart."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from fireugv.errors import FireUGVError
from fireugv.sim.floorplan import Rect
from fireugv.sim.layouts import LAYOUTS
from fireugv.sim.mapfile import ROS_KEYS, load_map, parse_map
from fireugv.sim.mapgen import (
    KINDS,
    TEST_KINDS,
    TRAIN_KINDS,
    VAL_KINDS,
    generate,
    ros_image,
    write_map,
    write_ros_map,
)
from fireugv.sim.topology import topology

ROOT = Path(__file__).resolve().parents[1]
MAPS = ROOT / "maps"


def _sets_module():
    spec = importlib.util.spec_from_file_location("generate_sets", MAPS / "generate_sets.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


SETS = _sets_module().sets()  # (set, name, kind, seed)


def _load(data: dict):
    return parse_map(data, f"<{data['name']}>", base_dir=ROOT)


def _rect(zone: dict) -> Rect:
    (cx, cy), (w, h) = zone["center"], zone["size"]
    return Rect(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)


def _occupied(spec, x: float, y: float) -> bool:
    rc, inside = spec.grid.world_to_cell(np.array([x, y]))
    return bool(inside and spec.occupancy[rc[0], rc[1]])


# -- the generator ------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("seed", [0, 7])
def test_every_kind_makes_a_closed_map_that_loads(kind, seed):
    data = generate(kind, seed)
    spec = _load(data)
    x0, x1, y0, y1 = spec.grid.extent
    assert 10.0 <= max(x1 - x0, y1 - y0) <= 30.0
    assert min(x1 - x0, y1 - y0) >= 5.0
    # closed: the floor reachable from the spawn zones never touches the map's rim
    _, labels = _components(~spec.occupancy)
    reach = np.unique(labels[spec.spawn_mask])
    rim = np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])
    assert not np.isin(reach, rim).any()
    # every layer filled sensibly
    assert 1 <= len(data["fire_zones"]) <= 3 and 1 <= len(data["heat_sources"]) <= 3
    assert len(data["carts"]) <= 2 and len(data["spawn_zones"]) >= 1 and len(data["doors"]) >= 1
    assert data["kind"] == kind and data["seed"] == seed
    # a heat source a robot closing on a fire will see
    gaps = [_rect(h).gap(_rect(f)) for h in data["heat_sources"] for f in data["fire_zones"]]
    assert min(gaps) <= 4.0
    # fire zones away from where the robot starts (fires spawn >= 2 m from it)
    spawns = [_rect(s) for s in data["spawn_zones"]]
    assert all(_rect(f).gap(s) >= 2.5 for f in data["fire_zones"] for s in spawns)


def _components(mask):
    import cv2

    return cv2.connectedComponents(mask.astype(np.uint8), connectivity=4)


@pytest.mark.parametrize("kind", KINDS)
def test_doors_sit_in_gaps_of_their_width_with_room_to_open(kind):
    """Wall just beyond both ends of the leaf, none across it; a slide leaf has wall to slide into
    (+axis, ``actors.Door``), a hinge leaf floor to swing over (counter-clockwise about its end)."""
    spec = _load(generate(kind, 3))
    assert spec.doors
    for d in spec.doors:
        ax, ay = math.cos(d.yaw), math.sin(d.yaw)
        nx, ny = -ay, ax  # the side a hinge leaf swings to

        def at(t, n=0.0, d=d, ax=ax, ay=ay, nx=nx, ny=ny):
            return _occupied(spec, d.cx + t * ax + n * nx, d.cy + t * ay + n * ny)

        half = d.width / 2
        assert at(-half - 0.08) and at(half + 0.08), d
        assert not any(at(t) for t in np.linspace(-half + 0.08, half - 0.08, 9)), d
        if d.kind == "slide":
            assert all(at(t) for t in np.linspace(half + 0.08, half + d.width, 8)), d
        else:  # the quarter disc swept about the hinge at -half
            for r in np.linspace(0.2, d.width - 0.05, 4):
                for a in np.linspace(0.2, math.pi / 2 - 0.1, 4):
                    assert not at(-half + r * math.cos(a), r * math.sin(a)), d


def test_kinds_are_the_layouts():
    assert set(KINDS) == set(LAYOUTS) and len(KINDS) == len(set(KINDS))


def test_same_seed_same_map_other_seed_other_layout():
    for kind in KINDS:
        assert generate(kind, 11) == generate(kind, 11)
        assert generate(kind, 11)["walls"] != generate(kind, 12)["walls"]


def test_unknown_kind_names_the_known_ones():
    with pytest.raises(ValueError, match="unknown map kind 'castle'.*corridor.*warehouse"):
        generate("castle", 0)
    with pytest.raises(FireUGVError):  # so the CLI reports it without a traceback
        generate("castle", 0)
    with pytest.raises(ValueError, match="seed"):
        generate("ring", -1)


def test_write_map_is_readable_yaml_that_loads_back(tmp_path):
    data = generate("office", 5)
    path = write_map(data, tmp_path / "sub" / "office.yaml")
    text = path.read_text()
    assert text.startswith("# office_5")
    assert "\n- {center: [" in text and "\nsmoke:\n  emission: " in text  # items on one line each
    assert yaml.safe_load(text) == data
    spec = load_map(path)
    assert spec.name == "office_5" and len(spec.doors) == len(data["doors"])


def test_ros_map_has_only_ros_keys_and_loads_with_defaults(tmp_path):
    source = _load(generate("rooms", 2))
    img = ros_image(source)
    assert img.shape == source.grid.shape and set(np.unique(img)) <= {0, 205, 254}
    path = write_ros_map(source, tmp_path / "plan.yaml")
    assert set(yaml.safe_load(path.read_text())) == ROS_KEYS
    spec = load_map(path)
    assert spec.geometry == "image" and spec.grid.resolution == 0.05
    assert not (spec.doors or spec.carts or spec.heat_sources or spec.spawn_zones)
    # occupancy round-trips: walls and heat sources of the source are walls of the image map
    assert np.array_equal(spec.occupancy[source.occupancy], np.ones(source.occupancy.sum(), bool))


# -- topology -------------------------------------------------------------------------------------


def _box_map(*inner: dict) -> dict:
    walls = [{"from": [0, 0], "to": [12, 0]}, {"from": [12, 0], "to": [12, 8]},
             {"from": [12, 8], "to": [0, 8]}, {"from": [0, 8], "to": [0, 0]}, *inner]  # fmt: skip
    return {"name": "box", "walls": walls, "spawn_zones": [{"center": [1.5, 1.5], "size": [1, 1]}]}


def test_topology_counts_cycles_round_blocks_but_not_round_pillars():
    assert topology(_load(_box_map())).loops == 0
    pillar = {"center": [6, 4], "size": [0.5, 0.5]}
    assert topology(_load(_box_map(pillar))).loops == 0
    block = {"center": [6, 4], "size": [6, 3]}
    assert topology(_load(_box_map(block))).loops == 1
    two = [{"center": [3.5, 4], "size": [3, 3]}, {"center": [8.5, 4], "size": [3, 3]}]
    assert topology(_load(_box_map(*two))).loops == 2


def test_topology_of_a_corridor_with_a_side_room(corridor_map):
    plain = topology(corridor_map)
    assert (plain.loops, plain.junctions, plain.dead_ends) == (0, 0, 2)
    data = _box_map({"from": [0, 3], "to": [5, 3]}, {"from": [6, 3], "to": [12, 3]},
                    {"from": [6, 3], "to": [6, 8]})  # fmt: skip
    side = topology(_load(data))  # a corridor along y < 3, a room north of it through a gap
    assert side.loops == 0 and side.junctions >= 1 and side.dead_ends >= 3


# -- the shipped sets -----------------------------------------------------------------------------


def test_the_sets_table():
    by_set = {s: [k for t, _, k, _ in SETS if t == s] for s in ("train", "val", "test")}
    assert sorted(by_set["train"]) == sorted(TRAIN_KINDS * 2)
    assert sorted(by_set["val"]) == sorted(VAL_KINDS)
    assert sorted(by_set["test"]) == sorted(TEST_KINDS)
    assert not set(TRAIN_KINDS) & set(TEST_KINDS)
    assert not set(VAL_KINDS) & set(TRAIN_KINDS + TEST_KINDS)
    assert len({seed for *_, seed in SETS}) == len(SETS)


@pytest.mark.parametrize("row", SETS, ids=[f"{s}/{n}" for s, n, _, _ in SETS])
def test_shipped_map_loads_and_is_what_the_script_writes(row):
    set_, name, kind, seed = row
    path = MAPS / set_ / f"{name}.yaml"
    spec = load_map(path)
    assert spec.name == name
    assert yaml.safe_load(path.read_text()) == generate(kind, seed, name=name), (
        f"{path} is stale: run python maps/generate_sets.py"
    )
    assert (MAPS / "png" / set_ / f"{name}.png").is_file()


def test_every_yaml_under_maps_loads():
    files = sorted(MAPS.rglob("*.yaml"))
    assert len(files) >= 19
    for path in files:
        load_map(path)
    ros = load_map(MAPS / "examples" / "ros_office.yaml")
    assert ros.geometry == "image" and not ros.spawn_zones and not ros.doors


def test_train_and_test_maps_differ_in_topology():
    def signatures(set_):
        return {n: topology(load_map(MAPS / s / f"{n}.yaml")).signature()
                for s, n, _, _ in SETS if s == set_}  # fmt: skip

    train, test = signatures("train"), signatures("test")
    assert not set(train.values()) & set(test.values()), (train, test)
    assert all(loops == 0 for loops, _, _ in train.values())  # trees of passages
    assert all(loops >= 1 for loops, _, _ in test.values())  # each has a cycle
