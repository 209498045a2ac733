"""Floor plans: rooms, corridors and halls as free rectangles, turned into a map dict.

A layout function (``layouts.py``) places ``Space`` rectangles, joins neighbours with doorways, and
adds what only it knows about (shelves, pillars, cart loops, machinery, where the robot starts).
``Plan.to_map`` then does the rest the same way for every kind:

1. walls: the ``WALL`` thick band round the union of spaces and doorways, so every plan is closed by
   construction; voids enclosed by walls are made solid; both are merged into few boxes;
2. carts whose loop comes closer to an obstacle than half its width, runs through a doorway or
   passes near a spawn zone are dropped; doors beside a cart loop slide (a hinge leaf would swing
   into it);
3. machinery (heat sources the layout asked for) goes against walls;
4. fire zones go in rooms and corridor dead ends that are far from every spawn zone along the plan's
   graph of spaces, clear of doorways (a hinge leaf sweeps its width), carts and obstacles;
5. a radiator goes against the wall nearest the first fire zone, so a robot closing on a fire sees a
   hot thing that is not one; up to two more go elsewhere;
6. smoke parameters and ``fire_count``.

Every coordinate is a multiple of ``Q`` (the map resolution), so walls rasterize exactly and the
map file reads in round numbers. All randomness comes from the plan's ``numpy`` generator.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from .walls import merge_cells

WALL = 0.15  # [m] wall thickness
Q = 0.05  # [m] design lattice and map resolution
DOOR_WIDTHS = (0.9, 0.95, 1.0, 1.05, 1.1)  # [m] a robot 0.5 m across passes with margin
DOOR_CLEAR = 1.4  # [m] fire and spawn zones keep this far from doorways (a hinge leaf sweeps 1.1 m)
CART_CLEAR = 0.9  # [m] fire and spawn zones keep this far from cart loops
SPAWN_CLEAR = (
    3.0  # [m] fire zones keep this far from spawn zones (fires spawn >= 2 m from the robot)
)
ZONE_INSET = 0.6  # [m] fire and spawn zones keep this far from walls
CART_SIZE = (0.9, 0.55)  # [m] length, width of a cart


def snap(x: float) -> float:
    """``x`` [m] on the ``Q`` lattice, as a short decimal."""
    return round(round(x / Q) * Q, 3)


@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle [m], ``x0 <= x1``, ``y0 <= y1``."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def w(self) -> float:
        return self.x1 - self.x0

    @property
    def h(self) -> float:
        return self.y1 - self.y0

    @property
    def center(self) -> tuple[float, float]:
        return ((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)

    def grow(self, m: float) -> Rect:
        return Rect(self.x0 - m, self.y0 - m, self.x1 + m, self.y1 + m)

    def overlaps(self, o: Rect) -> bool:
        """True where the two share interior area."""
        return self.x0 < o.x1 and o.x0 < self.x1 and self.y0 < o.y1 and o.y0 < self.y1

    def contains(self, x: float, y: float) -> bool:
        return self.x0 <= x <= self.x1 and self.y0 <= y <= self.y1

    def gap(self, o: Rect) -> float:
        """[m] Euclidean distance between the two (0 where they touch or overlap)."""
        dx = max(o.x0 - self.x1, self.x0 - o.x1, 0.0)
        dy = max(o.y0 - self.y1, self.y0 - o.y1, 0.0)
        return math.hypot(dx, dy)

    def minus(self, o: Rect) -> Rect:
        """The largest of the four parts of ``self`` outside ``o`` (``self`` if they don't overlap)."""
        if not self.overlaps(o):
            return self
        parts = [
            Rect(self.x0, self.y0, o.x0, self.y1),
            Rect(o.x1, self.y0, self.x1, self.y1),
            Rect(self.x0, self.y0, self.x1, o.y0),
            Rect(self.x0, o.y1, self.x1, self.y1),
        ]
        return max(parts, key=lambda r: min(r.w, r.h) if r.w > 0 and r.h > 0 else -1.0)

    def zone(self) -> dict:
        """The map-file form ``{center, size}``."""
        return {"center": list(self.center), "size": [self.w, self.h]}


@dataclass
class Space:
    rect: Rect
    role: str  # "corridor", "room" or "hall"


def _dist(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


@dataclass
class Plan:
    """A floor plan under construction. Coordinates [m]; the building's outer corner is (0, 0)."""

    rng: np.random.Generator
    description: str = ""
    spaces: list[Space] = field(default_factory=list)
    openings: list[tuple[Rect, int, int]] = field(default_factory=list)
    doors: list[dict] = field(default_factory=list)
    obstacles: list[Rect] = field(default_factory=list)
    carts: list[dict] = field(default_factory=list)
    spawns: list[Rect] = field(default_factory=list)
    machines: list[int] = field(default_factory=list)  # spaces that get one machine each
    # filled in by ``to_map``
    hot: list[Rect] = field(default_factory=list)  # heat sources placed so far
    fires: list[Rect] = field(default_factory=list)  # fire zones
    wall: np.ndarray = field(default=None, repr=False)  # (rows, cols) bool, the walls
    occupied: np.ndarray = field(default=None, repr=False)  # walls, obstacles, heat sources
    clearance: np.ndarray = field(default=None, repr=False)  # [m] to the nearest occupied cell

    # -- building ---------------------------------------------------------------------------------

    def space(self, x0: float, y0: float, x1: float, y1: float, role: str) -> int:
        """Add a free rectangle; returns its index."""
        self.spaces.append(Space(Rect(snap(x0), snap(y0), snap(x1), snap(y1)), role))
        return len(self.spaces) - 1

    def join(self, a: int, b: int, door: bool = True, width: float | None = None) -> None:
        """Cut a doorway (with a door leaf unless ``door=False``) through the wall between two spaces.

        The spaces must face each other across one wall (``WALL`` apart) with room for the doorway.
        """
        A, B = self.spaces[a].rect, self.spaces[b].rect
        if abs(B.x0 - A.x1 - WALL) < 1e-6 or abs(A.x0 - B.x1 - WALL) < 1e-6:
            vertical = True  # the wall runs along y
            lo, hi = max(A.y0, B.y0), min(A.y1, B.y1)
            w0, w1 = (A.x1, B.x0) if A.x1 < B.x0 else (B.x1, A.x0)
        elif abs(B.y0 - A.y1 - WALL) < 1e-6 or abs(A.y0 - B.y1 - WALL) < 1e-6:
            vertical = False
            lo, hi = max(A.x0, B.x0), min(A.x1, B.x1)
            w0, w1 = (A.y1, B.y0) if A.y1 < B.y0 else (B.y1, A.y0)
        else:
            raise ValueError(f"spaces {a} and {b} do not face each other across one wall")
        width = float(self.rng.choice(DOOR_WIDTHS)) if width is None else width
        margin = 0.3  # [m] of wall left beside the doorway
        span = hi - lo - width - 2 * margin
        if span < 0:
            raise ValueError(
                f"spaces {a} and {b} share {hi - lo:.2f} m of wall: too short for a door"
            )
        e0 = snap(lo + margin + self.rng.uniform(0.0, span))
        e0 = min(e0, snap(hi - margin - width))
        e1 = round(e0 + width, 3)
        opening = Rect(w0, e0, w1, e1) if vertical else Rect(e0, w0, e1, w1)
        self.openings.append((opening, a, b))
        if door:
            hinge_room = min(e0 - lo, hi - e1) >= width  # wall beside it for the leaf to fold onto
            self.doors.append(self._door(opening, vertical, hinge_room))

    def _door(self, opening: Rect, vertical: bool, hinge_ok: bool) -> dict:
        rng = self.rng
        mode = str(rng.choice(["schedule", "random", "open"], p=[0.7, 0.15, 0.15]))
        door = {
            "center": list(opening.center),
            "yaw": math.pi / 2 if vertical else 0.0,
            "width": round(opening.h if vertical else opening.w, 3),
            "kind": "hinge" if hinge_ok and rng.random() < 0.4 else "slide",
            "mode": mode,
        }
        if mode == "schedule":
            period = float(rng.integers(8, 21) * 2)  # [s] 16..40
            door["period"] = period
            door["open_time"] = float(round(period * rng.uniform(0.45, 0.75)))
            door["phase"] = float(rng.integers(0, int(period)))
        elif mode == "random":
            door["toggle_rate"] = round(float(rng.uniform(0.02, 0.06)), 3)
        return door

    def obstacle(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """A solid box (shelf, rack, pillar, crate) standing inside a space."""
        self.obstacles.append(Rect(snap(x0), snap(y0), snap(x1), snap(y1)))

    def cart_loop(self, loop: Rect, speed: float | None = None) -> None:
        """A cart driving round the rectangle ``loop`` counter-clockwise."""
        speed = round(float(self.rng.uniform(0.3, 0.6)), 2) if speed is None else speed
        r = Rect(snap(loop.x0), snap(loop.y0), snap(loop.x1), snap(loop.y1))
        path = [[r.x0, r.y0], [r.x1, r.y0], [r.x1, r.y1], [r.x0, r.y1]]
        self.carts.append({"path": path, "size": list(CART_SIZE), "speed": speed})

    def spawn_at(self, i: int, x: float, y: float, side: float = 1.5) -> None:
        """A spawn zone of about ``side`` [m] centred near (x, y), kept inside space ``i``."""
        inner = self.spaces[i].rect.grow(-ZONE_INSET)
        half = min(side, inner.w, inner.h) / 2
        cx = min(max(x, inner.x0 + half), inner.x1 - half)
        cy = min(max(y, inner.y0 + half), inner.y1 - half)
        self.spawns.append(Rect(snap(cx - half), snap(cy - half), snap(cx + half), snap(cy + half)))

    def machine_in(self, i: int) -> None:
        """Ask for one machine (a hot, solid heat source) against a wall of space ``i``."""
        self.machines.append(i)

    # -- finishing --------------------------------------------------------------------------------

    def to_map(self, name: str, kind: str, seed: int) -> dict:
        """The map dict in the format ``mapfile.parse_map`` reads (see ``maps/README.md``)."""
        if not self.spawns:
            raise ValueError("plan has no spawn zone")
        self._raster()
        self.carts = [c for c in self.carts if self._cart_ok(c)]
        for d in self.doors:
            if any(_path_gap(Rect(*d["center"], *d["center"]), c) < 1.4 for c in self.carts):
                d["kind"] = "slide"
        heat = [self._heat(i, "machinery") for i in self.machines[:2]]
        self.fires = fires = self._fire_zones()
        heat.append(self._heat(self._space_of(fires[0]), "radiator", near=fires[0]))
        others = [i for i, s in enumerate(self.spaces) if s.role in ("room", "corridor")]
        for _ in range(int(self.rng.integers(0, 3))):
            if others and sum(h is not None for h in heat) < 3:
                heat.append(self._heat(int(self.rng.choice(others)), "radiator"))
        heat = [h for h in heat if h is not None]
        rng = self.rng
        drift = rng.uniform(-0.04, 0.04, 2)
        data = {
            "name": name,
            "description": self.description,
            "kind": kind,
            "seed": int(seed),
            "resolution": Q,
            "walls": self._walls(),
            "doors": self.doors,
            "carts": self.carts,
            "fire_zones": [self._fire(r) for r in fires],
            "fire_count": [1, int(rng.integers(1, 4))],
            "heat_sources": heat,
            "spawn_zones": [r.zone() for r in self.spawns],
            "smoke": {
                "emission": round(float(rng.uniform(0.4, 0.9)), 2),
                "diffusion": round(float(rng.uniform(0.05, 0.12)), 3),
                "drift": [round(float(v), 3) for v in drift],
                "decay": round(float(rng.uniform(0.01, 0.04)), 3),
            },
        }
        return _rounded(data)

    def _cells(self, r: Rect) -> tuple[slice, slice]:
        return slice(round(r.y0 / Q), round(r.y1 / Q)), slice(round(r.x0 / Q), round(r.x1 / Q))

    def _raster(self) -> None:
        """Free space, walls and obstacles on the ``Q`` grid over the building [0, W] x [0, H]."""
        width = max(s.rect.x1 for s in self.spaces) + WALL
        height = max(s.rect.y1 for s in self.spaces) + WALL
        free = np.zeros((round(height / Q), round(width / Q)), dtype=bool)
        for r in [s.rect for s in self.spaces] + [o[0] for o in self.openings]:
            free[self._cells(r)] = True
        k = round(WALL / Q)
        band = cv2.dilate(free.astype(np.uint8), np.ones((2 * k + 1, 2 * k + 1), np.uint8))
        wall = band.astype(bool) & ~free
        void = ~free & ~wall
        _, labels = cv2.connectedComponents(void.astype(np.uint8), connectivity=4)
        rim = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
        wall |= void & ~np.isin(labels, rim)  # enclosed voids are solid
        self.wall = wall
        self.occupied = wall.copy()
        for r in self.obstacles:
            self.occupied[self._cells(r)] = True
        free_u8 = (~self.occupied).astype(np.uint8)
        self.clearance = cv2.distanceTransform(free_u8, cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * Q

    def _walls(self) -> list[dict]:
        boxes = []
        for r0, c0, r1, c1 in sorted(merge_cells(self.wall)):
            boxes.append(Rect(c0 * Q, r0 * Q, c1 * Q, r1 * Q).zone())
        return boxes + [r.zone() for r in self.obstacles]

    def _cart_ok(self, cart: dict) -> bool:
        """The loop clears obstacles by half the cart's width, doorways and spawn zones."""
        pts = np.array(cart["path"] + cart["path"][:1], dtype=np.float64)
        for p, q in zip(pts[:-1], pts[1:]):
            n = max(2, int(np.hypot(*(q - p)) / Q) + 1)
            xy = np.linspace(p, q, n)
            rows = np.clip((xy[:, 1] / Q).astype(int), 0, self.clearance.shape[0] - 1)
            cols = np.clip((xy[:, 0] / Q).astype(int), 0, self.clearance.shape[1] - 1)
            if (self.clearance[rows, cols] < cart["size"][1] / 2 + 0.1).any():
                return False
        if any(_path_gap(o, cart) < 0.3 for o, _, _ in self.openings):
            return False
        return all(_path_gap(s, cart) >= CART_CLEAR for s in self.spawns)

    def _space_of(self, r: Rect) -> int:
        x, y = r.center
        return next(i for i, s in enumerate(self.spaces) if s.rect.contains(x, y))

    def _distances(self) -> np.ndarray:
        """[m] walking distance (through doorway centres) from the nearest spawn zone to each space."""
        n = len(self.spaces)
        centers = [s.rect.center for s in self.spaces]
        adj: list[list[tuple[int, float]]] = [[] for _ in range(n)]
        for o, a, b in self.openings:
            w = _dist(centers[a], o.center) + _dist(o.center, centers[b])
            adj[a].append((b, w))
            adj[b].append((a, w))
        for a in range(n):
            for b in range(a + 1, n):
                if self.spaces[a].rect.overlaps(self.spaces[b].rect):
                    w = _dist(centers[a], centers[b])
                    adj[a].append((b, w))
                    adj[b].append((a, w))
        dist = np.full(n, np.inf)
        for z in self.spawns:
            i = self._space_of(z)
            dist[i] = min(dist[i], _dist(z.center, centers[i]))
        heap = [(d, i) for i, d in enumerate(dist) if np.isfinite(d)]
        heapq.heapify(heap)
        while heap:
            d, i = heapq.heappop(heap)
            if d > dist[i]:
                continue
            for j, w in adj[i]:
                if d + w < dist[j]:
                    dist[j] = d + w
                    heapq.heappush(heap, (d + w, j))
        return dist

    def _candidates(self, i: int) -> list[Rect]:
        """Where a fire zone may go in space ``i``: a room's middle, a hall's corners, dead ends."""
        s = self.spaces[i]
        r = s.rect.grow(-ZONE_INSET)
        if r.w <= 0 or r.h <= 0:
            return []
        if s.role == "room" and max(r.w, r.h) <= 6.0:
            return [r]
        if s.role in ("room", "hall"):
            a, b = min(3.0, r.w / 2), min(3.0, r.h / 2)
            return [
                Rect(r.x0, r.y0, r.x0 + a, r.y0 + b), Rect(r.x1 - a, r.y0, r.x1, r.y0 + b),
                Rect(r.x0, r.y1 - b, r.x0 + a, r.y1), Rect(r.x1 - a, r.y1 - b, r.x1, r.y1),
            ]  # fmt: skip
        full, out = s.rect, []
        along_x = full.w >= full.h
        length = full.w if along_x else full.h
        if length < 5.0:
            return []
        d = min(3.0, length / 3)
        lat = 0.5
        ends = (
            [Rect(full.x0, full.y0, full.x0 + 1.0, full.y1), Rect(full.x1 - 1.0, full.y0, full.x1, full.y1)]
            if along_x
            else [Rect(full.x0, full.y0, full.x1, full.y0 + 1.0), Rect(full.x0, full.y1 - 1.0, full.x1, full.y1)]
        )  # fmt: skip
        zones = (
            [Rect(full.x0 + lat, full.y0 + lat, full.x0 + d, full.y1 - lat), Rect(full.x1 - d, full.y0 + lat, full.x1 - lat, full.y1 - lat)]
            if along_x
            else [Rect(full.x0 + lat, full.y0 + lat, full.x1 - lat, full.y0 + d), Rect(full.x0 + lat, full.y1 - d, full.x1 - lat, full.y1 - lat)]
        )  # fmt: skip
        for end, zone in zip(ends, zones):
            if not any(end.overlaps(o.rect) for j, o in enumerate(self.spaces) if j != i):
                out.append(zone)  # a dead end: no other space continues it
        return out

    def _clear(self, r: Rect) -> Rect | None:
        """``r`` less what lies near doorways, carts, spawn zones and obstacles; None if too small."""
        keep_out = [o.grow(DOOR_CLEAR) for o, _, _ in self.openings]
        keep_out += [_path_rect(c).grow(CART_CLEAR) for c in self.carts]
        keep_out += [z.grow(SPAWN_CLEAR) for z in self.spawns]
        keep_out += [o.grow(0.5) for o in self.obstacles + self.hot]
        for k in keep_out:
            r = r.minus(k)
            if r.w < 0.6 or r.h < 0.6:
                return None
        return r

    def _fire_zones(self) -> list[Rect]:
        rng = self.rng
        dist = self._distances()
        cands = []
        for i in range(len(self.spaces)):
            for r in self._candidates(i):
                r = self._clear(r)
                if r is not None:
                    d = dist[i] + _dist(self.spaces[i].rect.center, r.center)
                    cands.append((d, i, r))
        if not cands:
            raise ValueError(
                "no room for a fire zone: every candidate is near a door, cart or spawn"
            )
        far = max(c[0] for c in cands)
        eligible = [c for c in cands if c[0] >= min(far, max(5.0, 0.5 * far))]
        chosen: list[tuple[int, Rect]] = []
        n = int(rng.integers(1, 4))
        for k in rng.permutation(len(eligible)):
            _, i, r = eligible[k]
            if len(chosen) < n and all(j != i and r.gap(c) > 1.0 for j, c in chosen):
                chosen.append((i, r))
        zones = []
        for _, r in chosen:
            w, h = min(r.w, snap(rng.uniform(1.2, 2.5))), min(r.h, snap(rng.uniform(1.2, 2.5)))
            x0 = snap(r.x0 + rng.uniform(0, r.w - w))
            y0 = snap(r.y0 + rng.uniform(0, r.h - h))
            zones.append(Rect(x0, y0, min(x0 + w, r.x1), min(y0 + h, r.y1)))
        return zones

    def _fire(self, r: Rect) -> dict:
        rng = self.rng
        lo = round(float(rng.uniform(0.3, 0.5)), 2)
        return {
            **r.zone(),
            "intensity": [lo, round(lo + float(rng.uniform(0.15, 0.4)), 2)],
            "radius": [0.2, round(float(rng.uniform(0.3, 0.4)), 2)],
        }

    def _heat(self, i: int, kind: str, near: Rect | None = None) -> dict | None:
        """A heat source against a wall of space ``i`` (nearest ``near`` if given), or None."""
        rng = self.rng
        s = self.spaces[i].rect
        if kind == "machinery":
            long, deep = snap(rng.uniform(1.0, 1.6)), snap(rng.uniform(0.6, 0.9))
            temp, height = float(rng.integers(45, 91)), snap(rng.uniform(1.0, 1.6))
        else:
            long, deep = snap(rng.uniform(0.8, 1.4)), 0.15
            temp, height = float(rng.integers(45, 81)), snap(rng.uniform(0.5, 0.9))
        best, best_gap = None, math.inf
        for _ in range(40):
            side = int(rng.integers(4))
            horizontal = side < 2  # against the south or north wall
            lw, lh = (long, deep) if horizontal else (deep, long)
            if lw > s.w - 0.1 or lh > s.h - 0.1:
                continue
            x0 = (
                snap(s.x0 + rng.uniform(0, s.w - lw))
                if horizontal
                else (s.x0 if side == 2 else s.x1 - lw)
            )
            y0 = (
                (s.y0 if side == 0 else s.y1 - lh)
                if horizontal
                else snap(s.y0 + rng.uniform(0, s.h - lh))
            )
            r = Rect(x0, y0, round(x0 + lw, 3), round(y0 + lh, 3))
            if not self._heat_fits(r, side):
                continue
            g = 0.0 if near is None else r.gap(near)
            if g < best_gap:
                best, best_gap = r, g
            if near is None:
                break
        if best is None:
            return None
        self.hot.append(best)
        self.occupied[self._cells(best)] = True
        return {
            **best.zone(), "temperature": temp, "height": height, "kind": kind,
        }  # fmt: skip

    def _heat_fits(self, r: Rect, side: int) -> bool:
        """Backed by a wall, on free floor, clear of doorways, zones, obstacles and cart loops."""
        rows, cols = self._cells(r)
        back = {
            0: (slice(rows.start - 1, rows.start), cols), 1: (slice(rows.stop, rows.stop + 1), cols),
            2: (rows, slice(cols.start - 1, cols.start)), 3: (rows, slice(cols.stop, cols.stop + 1)),
        }[side]  # fmt: skip
        if not self.wall[back].all() or self.occupied[rows, cols].any():
            return False
        if any(r.gap(o) < 0.6 for o, _, _ in self.openings):
            return False
        if any(r.gap(z) < 0.5 for z in self.spawns + self.fires + self.hot + self.obstacles):
            return False
        return all(_path_gap(r, c) >= c["size"][1] / 2 + 0.35 for c in self.carts)


def _path_rect(cart: dict) -> Rect:
    xy = np.asarray(cart["path"], dtype=np.float64)
    return Rect(*xy.min(0), *xy.max(0))


def _path_gap(r: Rect, cart: dict) -> float:
    """[m] distance from ``r`` to the cart's (axis-aligned) loop."""
    pts = cart["path"] + cart["path"][:1]
    return min(
        r.gap(Rect(min(p[0], q[0]), min(p[1], q[1]), max(p[0], q[0]), max(p[1], q[1])))
        for p, q in zip(pts[:-1], pts[1:])
    )


def _rounded(v, key: str = ""):
    """Plain Python values: lengths rounded to the millimetre, angles to 0.1 mrad."""
    if isinstance(v, dict):
        return {k: _rounded(x, k) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_rounded(x, key) for x in v]
    if isinstance(v, (bool, str)) or v is None:
        return v
    if isinstance(v, (int, np.integer)):
        return int(v)
    return round(float(v), 4 if key == "yaw" else 3) + 0.0  # + 0.0: no "-0.0" in the file
