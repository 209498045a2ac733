"""Procedural map layouts: ``generate(kind, seed)`` -> a map dict; ``write_map`` -> readable YAML.

Every kind is a function in ``layouts.py`` that lays out rooms, corridors and halls from
``numpy.random.default_rng(seed)`` alone (same seed, same map; another seed, another layout);
``floorplan.Plan`` finishes them all the same way: walls round the free space, doors, carts, fire
zones far from the spawn zones, heat sources (one beside the first fire), smoke. Every map is 10 to
30 m across, closed, and passes ``mapfile.load_map``.

The kinds are grouped by the set they ship in: the test kinds' topologies (cycles of passages) are
found in no train kind, so a test result measures generalisation to new layouts, not to new seeds of
seen ones. ``maps/README.md`` shows one of each.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from ..errors import FireUGVError
from .layouts import LAYOUTS
from .mapfile import MapSpec

TRAIN_KINDS = ("corridor", "rooms", "l_corridor", "hall", "storage")
VAL_KINDS = ("cross", "z_corridor", "twin_halls")
TEST_KINDS = ("ring", "t_junction", "office", "warehouse", "u_corridor")
KINDS = TRAIN_KINDS + VAL_KINDS + TEST_KINDS


class GenerateError(FireUGVError, ValueError):
    """``generate`` was asked for a kind it does not know, or given a bad seed."""


# ROS map_server pixel values (trinary, negate 0): occupied, free, unknown
ROS_OCCUPIED, ROS_FREE, ROS_UNKNOWN = 0, 254, 205


def generate(kind: str, seed: int, name: str | None = None) -> dict:
    """A new layout of ``kind`` as a map dict (the format of ``maps/README.md``).

    Parameters
    ----------
    kind : one of ``KINDS``.
    seed : seeds ``numpy.random.default_rng``; the only source of randomness.
    name : the map's ``name`` (default ``"<kind>_<seed>"``).

    Raises
    ------
    GenerateError (a ValueError) : for an unknown kind, naming the known ones, or a bad seed.
    """
    if kind not in LAYOUTS:
        raise GenerateError(f"unknown map kind {kind!r}: expected one of {', '.join(KINDS)}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise GenerateError(f"seed: expected an integer >= 0, got {seed!r}")
    plan = LAYOUTS[kind](np.random.default_rng(int(seed)))
    return plan.to_map(name or f"{kind}_{seed}", kind, int(seed))


class _Flow(list):
    """A list written on one line: ``[x, y]``."""


class _FlowMap(dict):
    """A mapping written on one line: ``{center: [x, y], size: [w, h]}``."""


def _dumper():
    import yaml

    class Dumper(yaml.SafeDumper):
        pass

    Dumper.add_representer(
        _Flow, lambda d, v: d.represent_sequence("tag:yaml.org,2002:seq", v, flow_style=True)
    )
    Dumper.add_representer(
        _FlowMap,
        lambda d, v: d.represent_mapping("tag:yaml.org,2002:map", v.items(), flow_style=True),
    )
    return Dumper


def _styled(v, depth: int = 0):
    """Top level and ``smoke`` in block style; list items and number lists on one line each."""
    if isinstance(v, dict):
        items = {k: _styled(x, depth + 1) for k, x in v.items()}
        return _FlowMap(items) if depth >= 2 else items
    if isinstance(v, list):
        items = [_styled(x, depth + 1) for x in v]
        flat = all(not isinstance(x, dict) for x in v)
        return _Flow(items) if flat else items
    return v


def write_map(data: dict, path: str | Path) -> Path:
    """Write a map dict as YAML: one line per wall, door, cart and zone, lengths in mm precision.

    A header comment says how the map was made (``kind`` and ``seed`` keys, when present).
    """
    import yaml

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    body = yaml.dump(
        _styled(data), Dumper=_dumper(), sort_keys=False, width=10_000, allow_unicode=True
    )
    head = f"# {data.get('name', path.stem)}: a fireugv map (format: maps/README.md)\n"
    if "kind" in data and "seed" in data:
        head += (
            f"# made by fireugv.sim.mapgen.generate({data['kind']!r}, {data['seed']}); "
            "the shipped sets: python maps/generate_sets.py\n"
        )
    path.write_text(head + body)
    return path


def ros_image(spec: MapSpec) -> np.ndarray:
    """(rows, cols) uint8 ROS ``map_server`` image of ``spec``'s static occupancy, row 0 at the top.

    Walls and heat sources are occupied (0), the floor of the building the robot's spawn area
    belongs to is free (254), the rest (outside the building, enclosed voids) unknown (205), as a
    SLAM map leaves what it never saw.
    """
    floor = (~spec.occupancy).astype(np.uint8)
    _, labels = cv2.connectedComponents(floor, connectivity=4)
    inside = np.isin(labels, np.unique(labels[spec.spawn_mask])) & ~spec.occupancy
    img = np.full(spec.grid.shape, ROS_UNKNOWN, dtype=np.uint8)
    img[inside] = ROS_FREE
    img[spec.occupancy] = ROS_OCCUPIED
    return np.ascontiguousarray(np.flipud(img))


def write_ros_map(spec: MapSpec, path: str | Path) -> Path:
    """Write ``spec`` as a bare ROS ``map_server`` map: ``path`` (YAML) and a PGM beside it.

    Only the ROS keys are written (no semantic layers), so loading it exercises the defaults:
    spawn and fire zones anywhere in the largest connected free region, unknown pixels as walls.
    """
    g = spec.grid
    return write_ros_image(ros_image(spec), g.resolution, (g.origin_x, g.origin_y), path)


def write_ros_image(image: np.ndarray, resolution: float, origin, path: str | Path) -> Path:
    """Write a north-up trinary ROS image (``ROS_OCCUPIED`` / ``ROS_FREE`` / ``ROS_UNKNOWN``) as a
    ``map_server`` map: ``path`` (YAML, the ROS keys only) and a PGM beside it; ``origin`` [m] is
    the world position of the image's lower-left pixel corner."""
    import yaml

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    pgm = path.with_suffix(".pgm")
    if not cv2.imwrite(str(pgm), image):
        raise OSError(f"{pgm}: could not write the image")
    meta = {
        "image": pgm.name,
        "resolution": float(resolution),
        "origin": _Flow([round(float(origin[0]), 4), round(float(origin[1]), 4), 0.0]),
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
        "mode": "trinary",
    }
    path.write_text(yaml.dump(meta, Dumper=_dumper(), sort_keys=False))
    return path


def loop_building(width: float, height: float, seed: int, corridor: float = 2.0) -> dict:
    """A bare loop corridor ``corridor`` [m] wide round a solid core, ``width`` x ``height`` [m]
    outside, as a map dict (walls only): the building a SLAM benchmark drives laps of.

    Buttresses 0.2-0.4 m deep and 0.4-1.6 m wide stand out of both walls every 2-7 m (seeded), so
    that a scan fixes the robot's place along a stretch of corridor as a real building's door
    frames and columns do; their depth leaves the corridor's centre line clear for the robot.
    """
    if min(width, height) < 3 * corridor:
        raise GenerateError(
            f"loop_building: {width} x {height} m is too small for a {corridor} m loop"
        )
    rng = np.random.default_rng(seed)
    t = 0.2  # [m] wall thickness
    walls = [
        {"from": [0.0, 0.0], "to": [width, 0.0], "thickness": t},
        {"from": [width, 0.0], "to": [width, height], "thickness": t},
        {"from": [width, height], "to": [0.0, height], "thickness": t},
        {"from": [0.0, height], "to": [0.0, 0.0], "thickness": t},
        {"center": [width / 2, height / 2], "size": [width - 2 * corridor, height - 2 * corridor]},
    ]
    c = corridor
    # each side of the corridor's two walls: (start, end, the wall's inward unit normal)
    sides = [
        ((c, 0.0), (width - c, 0.0), (0, 1)), ((width, c), (width, height - c), (-1, 0)),
        ((width - c, height), (c, height), (0, -1)), ((0.0, height - c), (0.0, c), (1, 0)),
        ((c, c), (width - c, c), (0, -1)), ((width - c, c), (width - c, height - c), (1, 0)),
        ((width - c, height - c), (c, height - c), (0, 1)), ((c, height - c), (c, c), (-1, 0)),
    ]  # fmt: skip
    for (x0, y0), (x1, y1), (nx, ny) in sides:
        length = float(np.hypot(x1 - x0, y1 - y0))
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        s = float(rng.uniform(1.0, 4.0))
        while s < length - 1.0:
            depth, wide = float(rng.uniform(0.2, 0.4)), float(rng.uniform(0.4, 1.6))
            cx, cy = (
                x0 + ux * (s + wide / 2) + nx * depth / 2,
                y0 + uy * (s + wide / 2) + ny * depth / 2,
            )
            size = [wide, depth] if ux else [depth, wide]
            walls.append(
                {"center": [round(cx, 3), round(cy, 3)], "size": [round(v, 3) for v in size]}
            )
            s += wide + float(rng.uniform(2.0, 7.0))
    return {"name": f"loop_{width:g}x{height:g}", "walls": walls}


def loop_waypoints(width: float, height: float, corridor: float = 2.0) -> np.ndarray:
    """(4, 2) [m] the corners of ``loop_building``'s corridor centre line, counter-clockwise from
    the lower left."""
    h = corridor / 2
    return np.array([[h, h], [width - h, h], [width - h, height - h], [h, height - h]])
