"""Write the shipped map sets, their PNGs and the table in maps/README.md.

    python maps/generate_sets.py

Idempotent: the same fireugv version writes the same files byte for byte. The sets are fixed by the
table below (set, name, kind, seed); `fireugv.sim.mapgen.generate(kind, seed)` makes each layout.
Train and test use different kinds, chosen so that their topologies differ (train layouts are trees
of passages; every test layout has cycles), and val uses kinds of its own, for choosing checkpoints.

| set   | name          | kind        | seed |
|-------|---------------|-------------|------|
| train | corridor_a    | corridor    | 101  |
| train | corridor_b    | corridor    | 102  |
| train | rooms_a       | rooms       | 103  |
| train | rooms_b       | rooms       | 104  |
| train | l_corridor_a  | l_corridor  | 105  |
| train | l_corridor_b  | l_corridor  | 106  |
| train | hall_a        | hall        | 107  |
| train | hall_b        | hall        | 108  |
| train | storage_a     | storage     | 109  |
| train | storage_b     | storage     | 110  |
| val   | cross_a       | cross       | 201  |
| val   | z_corridor_a  | z_corridor  | 202  |
| val   | twin_halls_a  | twin_halls  | 203  |
| test  | ring_a        | ring        | 301  |
| test  | t_junction_a  | t_junction  | 302  |
| test  | office_a      | office      | 303  |
| test  | warehouse_a   | warehouse   | 304  |
| test  | u_corridor_a  | u_corridor  | 305  |

Besides: maps/examples/ros_office.yaml + .pgm, a bare ROS map_server map (only the ROS keys) made by
rasterizing `generate("office", 401)`, to show that any ROS map loads; and
maps/examples/ros_loop_20x14 and ros_loop_50x30, bare loop corridors (`mapgen.loop_building`) that
`benchmarks/bench_slam.py --part loops` drives laps of.
"""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

MAPS = Path(__file__).resolve().parent
sys.path.insert(0, str(MAPS.parent))  # run from a checkout without installing

from fireugv.mapview import render_map  # noqa: E402
from fireugv.sim.mapfile import MapSpec, load_map, parse_map  # noqa: E402
from fireugv.sim.mapgen import generate, loop_building, write_map, write_ros_map  # noqa: E402
from fireugv.sim.topology import topology  # noqa: E402

ROS_EXAMPLE = ("office", 401)
LOOP_EXAMPLES = ((20.0, 14.0, 1), (50.0, 30.0, 2))  # width, height [m], seed
TABLE_START, TABLE_END = "<!-- maps-table: written by generate_sets.py -->", "<!-- /maps-table -->"


def sets() -> list[tuple[str, str, str, int]]:
    """(set, name, kind, seed) rows of the table in this module's docstring."""
    rows = re.findall(r"^\| (train|val|test) +\| (\w+) +\| (\w+) +\| (\d+) +\|$", __doc__, re.M)
    return [(s, name, kind, int(seed)) for s, name, kind, seed in rows]


def summary_row(set_: str, path: Path, spec: MapSpec, kind: str, seed: int | str) -> str:
    x0, x1, y0, y1 = spec.grid.extent
    topo = topology(spec)
    png = f"png/{set_}/{path.stem}.png"
    return (
        f"| {set_} | [{spec.name}]({set_}/{path.name}) | {kind} | {seed} | {x1 - x0:.1f} x "
        f"{y1 - y0:.1f} | {len(spec.doors)} | {len(spec.carts)} | {len(spec.fire_zones)} | "
        f"{len(spec.heat_sources)} | {topo.loops} / {topo.junctions} / {topo.dead_ends} | "
        f"[png]({png}) |"
    )


def main() -> None:
    t0 = time.perf_counter()
    lines = [
        "| set | name | kind | seed | size [m] | doors | carts | fire zones | heat sources | "
        "loops / junctions / dead ends | picture |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for set_, name, kind, seed in sets():
        path = write_map(generate(kind, seed, name=name), MAPS / set_ / f"{name}.yaml")
        spec = load_map(path)
        render_map(spec, MAPS / "png" / set_ / f"{name}.png", title=f"{set_}/{name} ({kind})")
        lines.append(summary_row(set_, path, spec, kind, seed))
        print(f"wrote {path.relative_to(MAPS.parent)}")
    kind, seed = ROS_EXAMPLE
    source = parse_map(generate(kind, seed), f"generate({kind!r}, {seed})", base_dir=MAPS)
    ros = write_ros_map(source, MAPS / "examples" / "ros_office.yaml")
    spec = load_map(ros)
    title = "examples/ros_office (a bare ROS map)"
    render_map(spec, MAPS / "png" / "examples" / "ros_office.png", title=title)
    lines.append(summary_row("examples", ros, spec, "ROS image", f"({kind} {seed})"))
    print(f"wrote {ros.relative_to(MAPS.parent)} and {ros.with_suffix('.pgm').name}")
    for width, height, seed in LOOP_EXAMPLES:
        data = loop_building(width, height, seed)
        source = parse_map(data, f"loop_building({width}, {height}, {seed})", base_dir=MAPS)
        ros = write_ros_map(source, MAPS / "examples" / f"ros_{data['name']}.yaml")
        spec = load_map(ros)
        render_map(spec, MAPS / "png" / "examples" / f"{ros.stem}.png", title=f"examples/{ros.stem}")
        lines.append(summary_row("examples", ros, spec, "ROS image", f"(loop {seed})"))
        print(f"wrote {ros.relative_to(MAPS.parent)} and {ros.with_suffix('.pgm').name}")

    readme = MAPS / "README.md"
    text = readme.read_text() if readme.is_file() else ""
    if TABLE_START in text and TABLE_END in text:
        head, rest = text.split(TABLE_START, 1)
        _, tail = rest.split(TABLE_END, 1)
        readme.write_text(head + TABLE_START + "\n" + "\n".join(lines) + "\n" + TABLE_END + tail)
        print(f"updated the table in {readme.relative_to(MAPS.parent)}")
    print(f"done in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
