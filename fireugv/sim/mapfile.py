"""Map files: parse and validate a map YAML into a frozen ``MapSpec``.

The format is documented in ``maps/README.md``. Geometry is either a ROS ``map_server`` occupancy
image (``image``, ``resolution``, ``origin``, ``negate``, ``occupied_thresh``, ``free_thresh``) or a
list of ``walls`` (boxes or segments). Semantic layers (``doors``, ``carts``, ``fire_zones``,
``heat_sources``, ``spawn_zones``, ``smoke``) are optional. Every error names the file, the field and
what was expected, and nothing is built from a map that failed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from ..errors import MapError
from ..grid import GridSpec
from ..types import NAV_REACH
from .walls import Box, cells_to_boxes, rasterize_boxes, segment_box

ROS_KEYS = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}
TOP_KEYS = ROS_KEYS | {
    "name", "description", "walls", "bounds", "unknown", "doors", "carts", "fire_zones",
    "fire_count", "heat_sources", "spawn_zones", "smoke", "kind", "seed",
}  # fmt: skip
MIN_RES, MAX_RES = 0.005, 1.0
MAX_EXTENT = 200.0
CLEARANCE_MARGIN = 0.02  # [m] free space for the robot must clear walls by radius + this


@dataclass(frozen=True)
class DoorSpec:
    """A door leaf closing a gap in the walls. ``yaw`` is the direction along the leaf."""

    cx: float
    cy: float
    yaw: float
    width: float
    kind: str  # "slide" (moves along its axis) or "hinge" (swings 90 deg about one end)
    mode: str  # "schedule", "random", "open" or "closed"
    period: float  # [s] schedule period
    open_time: float  # [s] open part of each period
    phase: float  # [s] schedule offset
    toggle_rate: float  # [1/s] random mode: mean state changes per second

    def leaf_pose(self, frac: float) -> tuple[float, float, float]:
        """(x, y, yaw) of the leaf centre at open fraction ``frac`` (0 closed, 1 open).

        ``slide`` leaves move along their axis (+yaw) into a wall pocket; ``hinge`` leaves swing
        90 degrees counter-clockwise about the end at ``center - width/2 * axis``.
        """
        ax, ay = math.cos(self.yaw), math.sin(self.yaw)
        if self.kind == "slide":
            return (self.cx + frac * self.width * ax, self.cy + frac * self.width * ay, self.yaw)
        hx, hy = self.cx - self.width / 2 * ax, self.cy - self.width / 2 * ay
        ang = self.yaw + frac * math.pi / 2
        return (hx + self.width / 2 * math.cos(ang), hy + self.width / 2 * math.sin(ang), ang)


@dataclass(frozen=True)
class CartSpec:
    """A cart driving round a closed loop of waypoints at constant speed."""

    path: tuple[tuple[float, float], ...]
    length: float
    width: float
    speed: float


@dataclass(frozen=True)
class ZoneSpec:
    """An axis-aligned rectangle: centre and size [m]."""

    cx: float
    cy: float
    w: float
    h: float


@dataclass(frozen=True)
class SpawnZoneSpec(ZoneSpec):
    yaw: float | None = None  # [rad] fixed heading, or None for a random one


@dataclass(frozen=True)
class FireZoneSpec(ZoneSpec):
    intensity: tuple[float, float] = (0.4, 0.7)  # [-] initial intensity range
    radius: tuple[float, float] = (0.2, 0.35)  # [m] fire radius range


@dataclass(frozen=True)
class HeatSourceSpec(ZoneSpec):
    """A hot object that is not a fire (radiator, machinery): solid, hot in thermal, not flame-coloured."""

    temperature: float = 70.0  # [degC]
    height: float = 0.8  # [m]
    kind: str = "radiator"


@dataclass(frozen=True)
class SmokeSpec:
    emission: float = 0.6  # [density/s] at a fire of intensity 1
    diffusion: float = 0.08  # [m^2/s]
    drift: tuple[float, float] = (0.0, 0.0)  # [m/s] world frame
    decay: float = 0.02  # [1/s]


@dataclass(frozen=True, eq=False)
class MapSpec:
    """A validated map. Arrays are read-only, shape ``grid.shape``, row 0 at the smallest y.

    ``occupancy`` is the static geometry (walls and heat sources); ``free`` the cells where the robot
    centre fits (clearance >= robot radius); ``spawn_mask`` and ``fire_masks`` the cells episodes
    draw from.
    """

    name: str
    source: str
    geometry: str  # "image" or "walls"
    grid: GridSpec
    occupancy: np.ndarray
    walls: tuple[Box, ...]
    doors: tuple[DoorSpec, ...]
    carts: tuple[CartSpec, ...]
    fire_zones: tuple[FireZoneSpec, ...]
    fire_count: tuple[int, int]
    heat_sources: tuple[HeatSourceSpec, ...]
    spawn_zones: tuple[SpawnZoneSpec, ...]
    smoke: SmokeSpec
    clearance: np.ndarray  # [m] distance from each cell centre to the nearest static obstacle
    free: np.ndarray
    spawn_mask: np.ndarray
    fire_masks: tuple[np.ndarray, ...]
    robot_radius: float


class _Reader:
    """Reads one mapping of a map file, naming ``field`` paths in every error."""

    def __init__(self, source: str, data: Any, where: str, keys: set[str]):
        self.source, self.where = source, where
        if not isinstance(data, dict):
            self.fail("", f"expected a mapping, got {data!r}")
        unknown = sorted(set(map(str, data)) - keys)
        if unknown:
            self.fail(unknown[0], f"unknown key (expected one of: {', '.join(sorted(keys))})")
        self.data = data

    def path(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where and key else (self.where or key)

    def fail(self, key: str, msg: str):
        raise MapError(self.source, self.path(key), msg)

    def has(self, key: str) -> bool:
        return key in self.data and self.data[key] is not None

    def number(self, key, default=None, lo=-math.inf, hi=math.inf, lo_open=False) -> float:
        if not self.has(key):
            if default is None:
                self.fail(key, "missing (expected a number)")
            return float(default)
        v = self.data[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(key, f"expected a finite number, got {v!r}")
        if (v <= lo if lo_open else v < lo) or v > hi:
            rng = f"> {lo:g}" if lo_open else f">= {lo:g}"
            if hi != math.inf:
                rng += f" and <= {hi:g}"
            self.fail(key, f"expected a number {rng}, got {v!r}")
        return float(v)

    def integer(self, key, default, lo=0) -> int:
        v = self.data.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            self.fail(key, f"expected an integer >= {lo}, got {v!r}")
        return v

    def vector(self, key, n, default=None, positive=False) -> tuple[float, ...]:
        if not self.has(key):
            if default is None:
                self.fail(key, f"missing (expected a list of {n} numbers)")
            return tuple(default)
        v = self.data[key]
        ok = isinstance(v, (list, tuple)) and len(v) == n
        ok = ok and all(not isinstance(x, bool) and isinstance(x, (int, float)) for x in v)
        if not ok or not all(math.isfinite(x) for x in v):
            self.fail(key, f"expected a list of {n} finite numbers, got {v!r}")
        if positive and any(x <= 0 for x in v):
            self.fail(key, f"expected sizes > 0, got {v!r}")
        return tuple(float(x) for x in v)

    def range_pair(self, key, default, lo=0.0, hi=math.inf) -> tuple[float, float]:
        a, b = self.vector(key, 2, default)
        if not (lo <= a <= b <= hi):
            self.fail(
                key, f"expected [low, high] with {lo:g} <= low <= high <= {hi:g}, got {[a, b]}"
            )
        return (a, b)

    def choice(self, key, options, default) -> str:
        v = self.data.get(key, default)
        if v not in options:
            self.fail(key, f"expected one of {', '.join(options)}, got {v!r}")
        return v

    def items(self, key) -> list[tuple[str, Any]]:
        if not self.has(key):
            return []
        v = self.data[key]
        if not isinstance(v, list):
            self.fail(key, f"expected a list, got {v!r}")
        return [(f"{self.path(key)}[{i}]", item) for i, item in enumerate(v)]

    def sub(self, where: str, data: Any, keys: set[str]) -> _Reader:
        return _Reader(self.source, data, where, keys)


def load_map(path: str | Path, robot_radius: float = 0.25) -> MapSpec:
    """Load and validate a map file.

    Parameters
    ----------
    path : the map YAML.
    robot_radius : [m] radius of the robot's footprint, for free space and reachability.

    Raises
    ------
    MapError : naming the file, the field and what was expected.
    """
    import yaml

    path = Path(path)
    src = str(path)
    if not path.is_file():
        raise MapError(src, "", "file not found")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise MapError(src, "", f"not valid YAML ({exc})") from None
    return parse_map(data, src, base_dir=path.parent, robot_radius=robot_radius)


def parse_map(data: Any, source: str, base_dir: Path, robot_radius: float = 0.25) -> MapSpec:
    """Validate a map already read into Python values (see ``load_map``)."""
    top = _Reader(source, data if data is not None else {}, "", TOP_KEYS)
    has_image, has_walls = top.has("image"), top.has("walls")
    if has_image == has_walls:
        top.fail("image", "expected exactly one geometry: `image` (ROS map_server) or `walls`")
    if has_image:
        grid, occupancy, walls = _image_geometry(top, base_dir)
    else:
        grid, occupancy, walls = _wall_geometry(top)
    xmin, xmax, ymin, ymax = grid.extent
    if max(xmax - xmin, ymax - ymin) > MAX_EXTENT:
        top.fail(
            "", f"map is {xmax - xmin:.0f} x {ymax - ymin:.0f} m: expected at most {MAX_EXTENT:g} m"
        )

    heat = tuple(_heat_source(top, w, d, grid) for w, d in top.items("heat_sources"))
    if heat:
        occupancy = occupancy | rasterize_boxes([Box(h.cx, h.cy, h.w, h.h) for h in heat], grid)
    doors = tuple(_door(top, w, d, grid, occupancy) for w, d in top.items("doors"))
    blocked = occupancy.copy()
    closed = [d for d in doors if d.mode == "closed"]
    if closed:
        blocked |= rasterize_boxes([Box(d.cx, d.cy, d.width, 0.1, d.yaw) for d in closed], grid)
    clearance = _clearance(blocked, grid.resolution)
    free = clearance >= robot_radius + CLEARANCE_MARGIN
    if not free.any():
        top.fail("", f"no free space for a robot of radius {robot_radius:g} m")

    carts = tuple(_cart(top, w, d, grid, clearance) for w, d in top.items("carts"))
    spawn_zones = tuple(_spawn_zone(top, w, d, grid) for w, d in top.items("spawn_zones"))
    fire_zones = tuple(_fire_zone(top, w, d, grid) for w, d in top.items("fire_zones"))
    lo, hi = top.vector("fire_count", 2, (1, 1))
    if lo != int(lo) or hi != int(hi) or not 1 <= lo <= hi <= 16:
        top.fail(
            "fire_count",
            f"expected [low, high] integers with 1 <= low <= high <= 16, got {[lo, hi]}",
        )
    smoke = _smoke(top)

    n_lab, labels = cv2.connectedComponents(free.astype(np.uint8), connectivity=8)
    if spawn_zones:
        spawn_mask = np.zeros(grid.shape, dtype=bool)
        for i, z in enumerate(spawn_zones):
            cells = grid.rect_mask(z.cx, z.cy, z.w, z.h) & free
            if not cells.any():
                top.fail(
                    f"spawn_zones[{i}]",
                    f"zone lies inside a wall: no cell with {robot_radius + CLEARANCE_MARGIN:g} m "
                    "clearance for the robot",
                )
            spawn_mask |= cells
    else:
        sizes = np.bincount(labels[free], minlength=n_lab)
        spawn_mask = labels == int(np.argmax(sizes))
    reachable = np.isin(labels, np.unique(labels[spawn_mask]))
    near_reachable = _clearance(reachable, grid.resolution)  # [m] to the nearest reachable cell

    zones = fire_zones or (
        FireZoneSpec((xmin + xmax) / 2, (ymin + ymax) / 2, xmax - xmin, ymax - ymin),
    )
    fire_masks = []
    for i, z in enumerate(zones):
        where = f"fire_zones[{i}]" if fire_zones else "fire_zones (default: whole map)"
        rect = grid.rect_mask(z.cx, z.cy, z.w, z.h) if fire_zones else np.ones(grid.shape, bool)
        room = rect & (clearance >= z.radius[1])
        if not room.any():
            top.fail(where, f"no free cell with {z.radius[1]:g} m clearance for a fire")
        cells = room & (near_reachable <= z.radius[0] + NAV_REACH)
        if not fire_zones:
            cells &= reachable
        if not cells.any():
            top.fail(where, "unreachable from every spawn zone (no free path for the robot)")
        fire_masks.append(cells)

    def frozen(a):
        a = np.ascontiguousarray(a)
        a.setflags(write=False)
        return a

    return MapSpec(
        name=str(data.get("name") or Path(source).stem)
        if isinstance(data, dict)
        else Path(source).stem,
        source=source,
        geometry="image" if has_image else "walls",
        grid=grid,
        occupancy=frozen(occupancy),
        walls=tuple(walls),
        doors=doors,
        carts=carts,
        fire_zones=zones,
        fire_count=(int(lo), int(hi)),
        heat_sources=heat,
        spawn_zones=spawn_zones,
        smoke=smoke,
        clearance=frozen(clearance),
        free=frozen(free),
        spawn_mask=frozen(spawn_mask),
        fire_masks=tuple(frozen(m) for m in fire_masks),
        robot_radius=robot_radius,
    )


def _clearance(obstacle: np.ndarray, resolution: float) -> np.ndarray:
    """[m] distance from each cell centre to the nearest obstacle cell (exact Euclidean)."""
    if not obstacle.any():
        return np.full(obstacle.shape, np.inf, dtype=np.float32)
    dist = cv2.distanceTransform((~obstacle).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return dist * np.float32(resolution)


def _image_geometry(top: _Reader, base_dir: Path):
    raw = top.data["image"]
    if not isinstance(raw, str) or not raw:
        top.fail("image", f"expected a path to an image file, got {raw!r}")
    img_path = Path(raw) if Path(raw).is_absolute() else base_dir / raw
    if not img_path.is_file():
        top.fail("image", f"image file not found: {img_path}")
    img = cv2.imread(str(img_path), cv2.IMREAD_UNCHANGED)
    if img is None:
        top.fail("image", f"cannot read {img_path} as an image (expected PGM/PNG)")
    if img.ndim == 3:
        img = cv2.cvtColor(img[..., :3], cv2.COLOR_BGR2GRAY)
    if img.dtype != np.uint8:
        img = (img.astype(np.float64) * 255.0 / max(np.iinfo(img.dtype).max, 1)).astype(np.uint8)
    res = top.number("resolution", lo=MIN_RES, hi=MAX_RES)
    ox, oy, oyaw = top.vector("origin", 3)
    if oyaw != 0:
        top.fail("origin", f"expected yaw 0 (rotated map images are not supported), got {oyaw:g}")
    negate = top.integer("negate", 0)
    if negate not in (0, 1):
        top.fail("negate", f"expected 0 or 1, got {negate!r}")
    occ_t = top.number("occupied_thresh", 0.65, 0.0, 1.0)
    free_t = top.number("free_thresh", 0.196, 0.0, 1.0)
    if free_t >= occ_t:
        top.fail("free_thresh", f"expected < occupied_thresh ({occ_t:g}), got {free_t:g}")
    mode = top.choice("mode", ("trinary", "scale", "raw"), "trinary")
    unknown = top.choice("unknown", ("wall", "free"), "wall")
    if top.has("bounds"):
        top.fail("bounds", "only for `walls` maps: an image map's bounds are its image")
    img = np.flipud(img)  # image row 0 is the top (largest y)
    if mode == "raw":  # pixel values are occupancy percentages; above 100 means unknown
        occ_prob = img.astype(np.float32) / 100.0
        unknown_px = img > 100
    else:
        p = img.astype(np.float32) / 255.0
        occ_prob = p if negate else 1.0 - p
        # trinary: between the thresholds is unknown; scale: an intermediate (free) occupancy
        unknown_px = (
            (occ_prob >= free_t) & (occ_prob <= occ_t)
            if mode == "trinary"
            else np.zeros_like(p, bool)
        )
    occupied = (occ_prob > occ_t) & ~unknown_px
    if unknown == "wall":
        occupied |= unknown_px
    grid = GridSpec(ox, oy, res, img.shape[1], img.shape[0])
    return grid, np.ascontiguousarray(occupied), cells_to_boxes(occupied, grid)


def _wall_geometry(top: _Reader):
    res = top.number("resolution", 0.05, MIN_RES, MAX_RES)
    walls: list[Box] = []
    for where, item in top.items("walls"):
        if isinstance(item, dict) and "from" in item:
            r = top.sub(where, item, {"from", "to", "thickness"})
            x0, y0 = r.vector("from", 2)
            x1, y1 = r.vector("to", 2)
            t = r.number("thickness", 0.15, 0.0, lo_open=True)
            if math.hypot(x1 - x0, y1 - y0) <= 0:
                r.fail("to", "expected a segment of non-zero length")
            walls.append(segment_box(x0, y0, x1, y1, t))
        else:
            r = top.sub(where, item, {"center", "size", "yaw"})
            cx, cy = r.vector("center", 2)
            w, h = r.vector("size", 2, positive=True)
            walls.append(Box(cx, cy, w, h, r.number("yaw", 0.0)))
    if not walls:
        top.fail("walls", "expected at least one wall")
    corners = np.concatenate([b.corners() for b in walls])
    if top.has("bounds"):
        xmin, ymin, xmax, ymax = top.vector("bounds", 4)
        if xmax <= xmin or ymax <= ymin:
            top.fail(
                "bounds",
                f"expected [xmin, ymin, xmax, ymax] with max > min, got {top.data['bounds']}",
            )
    else:
        (xmin, ymin), (xmax, ymax) = corners.min(0) - 2 * res, corners.max(0) + 2 * res
    for key in ("origin", "negate", "occupied_thresh", "free_thresh", "mode", "unknown"):
        if top.has(key):
            top.fail(key, "only for `image` maps (ROS map_server fields)")
    outside = corners[(corners[:, 0] < xmin - 1e-6) | (corners[:, 0] > xmax + 1e-6)
                      | (corners[:, 1] < ymin - 1e-6) | (corners[:, 1] > ymax + 1e-6)]  # fmt: skip
    if len(outside):
        top.fail(
            "bounds", f"walls extend outside the bounds (a corner at {tuple(outside[0].round(3))})"
        )
    grid = GridSpec.covering(xmin, ymin, xmax, ymax, res)
    return grid, rasterize_boxes(walls, grid), walls


def _inside(r: _Reader, key: str, grid: GridSpec, pts) -> None:
    xmin, xmax, ymin, ymax = grid.extent
    for x, y in pts:
        if not (xmin - 1e-6 <= x <= xmax + 1e-6 and ymin - 1e-6 <= y <= ymax + 1e-6):
            r.fail(key, f"expected inside the map [{xmin:g}, {xmax:g}] x [{ymin:g}, {ymax:g}] m, "
                   f"got a point at ({x:g}, {y:g})")  # fmt: skip


def _zone_fields(r: _Reader, grid: GridSpec) -> dict[str, float]:
    cx, cy = r.vector("center", 2)
    w, h = r.vector("size", 2, positive=True)
    _inside(r, "size", grid, [(cx - w / 2, cy - h / 2), (cx + w / 2, cy + h / 2)])
    return {"cx": cx, "cy": cy, "w": w, "h": h}


def _spawn_zone(top, where, d, grid) -> SpawnZoneSpec:
    r = top.sub(where, d, {"center", "size", "yaw"})
    return SpawnZoneSpec(**_zone_fields(r, grid), yaw=r.number("yaw") if r.has("yaw") else None)


def _fire_zone(top, where, d, grid) -> FireZoneSpec:
    r = top.sub(where, d, {"center", "size", "intensity", "radius"})
    return FireZoneSpec(
        **_zone_fields(r, grid),
        intensity=r.range_pair("intensity", (0.4, 0.7), 0.0, 1.0),
        radius=r.range_pair("radius", (0.2, 0.35), 0.05, 2.0),
    )


def _heat_source(top, where, d, grid) -> HeatSourceSpec:
    r = top.sub(where, d, {"center", "size", "temperature", "height", "kind"})
    kind = r.data.get("kind", "radiator")
    if not isinstance(kind, str):
        r.fail("kind", f"expected a name, got {kind!r}")
    return HeatSourceSpec(
        **_zone_fields(r, grid),
        temperature=r.number("temperature", 70.0, -50.0, 1000.0),
        height=r.number("height", 0.8, 0.0, 5.0, lo_open=True),
        kind=kind,
    )


def _door(top, where, d, grid, occupancy) -> DoorSpec:
    keys = {"center", "yaw", "width", "kind", "mode", "period", "open_time", "phase", "toggle_rate"}
    r = top.sub(where, d, keys)
    cx, cy = r.vector("center", 2)
    _inside(r, "center", grid, [(cx, cy)])
    period = r.number("period", 20.0, 0.0, lo_open=True)
    open_time = r.number("open_time", period / 2, 0.0, period)
    door = DoorSpec(
        cx, cy, r.number("yaw", 0.0), r.number("width", 0.9, 0.0, 5.0, lo_open=True),
        kind=r.choice("kind", ("slide", "hinge"), "slide"),
        mode=r.choice("mode", ("schedule", "random", "open", "closed"), "schedule"),
        period=period, open_time=open_time, phase=r.number("phase", 0.0),
        toggle_rate=r.number("toggle_rate", 0.05, 0.0),
    )  # fmt: skip
    _check_door_fits(r, door, grid, occupancy)
    return door


def _leaf_points(door: DoorSpec, frac: float, inset: float) -> np.ndarray:
    """(k, 2) points along the leaf's centre line at ``frac``, ``inset`` [m] short of each end."""
    x, y, yaw = door.leaf_pose(frac)
    t = np.linspace(-door.width / 2 + inset, door.width / 2 - inset, 9)
    return np.stack([x + t * math.cos(yaw), y + t * math.sin(yaw)], axis=1)


def _check_door_fits(r: _Reader, door: DoorSpec, grid: GridSpec, occupancy: np.ndarray) -> None:
    """A door closes a gap of its width: free where the closed leaf stands, walls at both ends,
    a wall pocket to slide into (slide) or free floor to swing over (hinge)."""

    def occupied(pts, grow=0):
        rc, inside = grid.world_to_cell(pts)
        occ = np.zeros(len(pts), dtype=bool)
        for dr in range(-grow, grow + 1):
            for dc in range(-grow, grow + 1):
                rr = np.clip(rc[:, 0] + dr, 0, grid.height - 1)
                cc = np.clip(rc[:, 1] + dc, 0, grid.width - 1)
                occ |= occupancy[rr, cc]
        return occ | ~inside

    ax = np.array([math.cos(door.yaw), math.sin(door.yaw)])
    inset = (
        0.1 + 2 * grid.resolution
    )  # leaves may overlap the gap's edges; rasters are a cell coarse
    if occupied(_leaf_points(door, 0.0, inset)).any():
        r.fail("center", "the closed leaf overlaps a wall: expected the door in a gap of its width")
    ends = np.array([door.cx, door.cy]) + np.outer([-1, 1], ax) * (door.width / 2 + 0.06)
    if not occupied(ends, grow=2).all():
        r.fail(
            "width",
            f"expected walls at both ends of the {door.width:g} m leaf (a gap of its width)",
        )
    if door.kind == "slide" and occupied(_leaf_points(door, 1.0, 0.1)).mean() < 0.75:
        r.fail(
            "yaw", "a slide door opens along +yaw into a wall pocket of its width: no wall there"
        )
    if door.kind == "hinge" and (
        occupied(_leaf_points(door, 0.5, 0.15)).any()
        or occupied(_leaf_points(door, 1.0, 0.15)).any()
    ):
        r.fail(
            "yaw", "a hinge door swings counter-clockwise about its -yaw end: no free floor there"
        )


def _cart(top, where, d, grid, clearance) -> CartSpec:
    r = top.sub(where, d, {"path", "size", "speed"})
    raw = r.data.get("path")
    if not isinstance(raw, list) or len(raw) < 2:
        r.fail("path", f"expected a list of at least 2 [x, y] waypoints, got {raw!r}")
    pts = [
        r.sub(f"{r.path('path')}[{i}]", {"p": p}, {"p"}).vector("p", 2) for i, p in enumerate(raw)
    ]
    _inside(r, "path", grid, pts)
    length, width = r.vector("size", 2, (0.8, 0.5), positive=True)
    speed = r.number("speed", 0.4, 0.0, 3.0)
    loop = pts + [pts[0]]
    for i in range(len(pts)):
        (x0, y0), (x1, y1) = loop[i], loop[i + 1]
        n = max(2, int(math.hypot(x1 - x0, y1 - y0) / grid.resolution) + 1)
        xy = np.stack([np.linspace(x0, x1, n), np.linspace(y0, y1, n)], axis=1)
        rc, inside = grid.world_to_cell(xy)
        if (clearance[rc[:, 0], rc[:, 1]] < width / 2).any():
            r.fail(
                "path", f"segment {i} (waypoint {i} to {(i + 1) % len(pts)}) runs through a wall"
            )
    return CartSpec(tuple(pts), length, width, speed)


def _smoke(top: _Reader) -> SmokeSpec:
    if not top.has("smoke"):
        return SmokeSpec()
    r = top.sub("smoke", top.data["smoke"], {"emission", "diffusion", "drift", "decay"})
    d = SmokeSpec()
    return SmokeSpec(
        emission=r.number("emission", d.emission, 0.0, 100.0),
        diffusion=r.number("diffusion", d.diffusion, 0.0, 10.0),
        drift=r.vector("drift", 2, d.drift),
        decay=r.number("decay", d.decay, 0.0, 10.0),
    )
