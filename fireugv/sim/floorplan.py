"""Floor plans: rooms, corridors and halls as free rectangles, turned into a map dict.

A layout function (``layouts.py``) places ``Space`` rectangles, joins neighbours with doorways, and
adds what only it knows about (shelves, pillars, cart loops, machinery, where the robot starts).
``Plan.to_map`` then finishes every kind the same way:

1. walls: the ``WALL`` thick band round the union of spaces and doorways, so every plan is closed by
   construction; voids enclosed by walls are made solid; both are merged into few boxes;
2. carts whose loop comes closer to an obstacle than half its width (and a margin), runs through a
   doorway or passes near a spawn zone are dropped;
3. doors, in the world's convention (``actors.Door``): a sliding leaf where the wall beside the gap
   has room for it, else a hinged one swinging into a room over free floor, else none (an archway);
4. machinery (the heat sources the layout asked for) against walls and shelves;
5. fire zones in rooms, corridor dead ends and aisles that are far from every spawn zone along the
   building's passages, clear of doorways (a hinge leaf sweeps its width), carts and obstacles;
6. a radiator against the wall nearest the first fire zone, so a robot closing on a fire sees a hot
   thing that is not one; up to two more heat sources elsewhere;
7. smoke parameters and ``fire_count``.

Every coordinate is a multiple of ``Q`` (the map resolution), so walls rasterize exactly and the
map file reads in round numbers. All randomness comes from the plan's ``numpy`` generator, drawn
in a fixed order.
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
SPAWN_CLEAR = 3.0  # [m] fire zones keep this far from spawn zones (fires start >= 2 m away)
ZONE_INSET = 0.6  # [m] fire zones keep this far from walls
SPAWN_INSET = 0.45  # [m] spawn zones keep this far from walls (the robot's radius and a margin)
CART_SIZE = (0.9, 0.55)  # [m] length, width of a cart
POCKET_SPARE = 0.05  # [m] wall beyond a slid-open leaf
HEAT_FRONT = 1.2  # [m] free floor in front of a heat source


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

    def clip(self, o: Rect) -> Rect:
        """The part of ``self`` inside ``o`` (may be empty: ``w`` or ``h`` <= 0)."""
        return Rect(max(self.x0, o.x0), max(self.y0, o.y0), min(self.x1, o.x1), min(self.y1, o.y1))

    def minus(self, o: Rect) -> Rect:
        """The largest of the four parts of ``self`` outside ``o`` (``self`` if they're apart)."""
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


@dataclass(frozen=True)
class Doorway:
    """A gap through one wall between spaces ``a`` and ``b``; a door closes it if ``door``."""

    rect: Rect  # the gap, wall thickness deep
    a: int
    b: int
    vertical: bool  # the wall runs along y
    lo: float  # [m] the stretch of wall the two spaces share, along the wall
    hi: float
    door: bool


def _dist(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


@dataclass
class Plan:
    """A floor plan under construction. Coordinates [m]; the building's outer corner is (0, 0)."""

    rng: np.random.Generator
    description: str = ""
    spaces: list[Space] = field(default_factory=list)
    openings: list[Doorway] = field(default_factory=list)
    obstacles: list[Rect] = field(default_factory=list)
    carts: list[dict] = field(default_factory=list)
    spawns: list[Rect] = field(default_factory=list)
    machines: list[int] = field(default_factory=list)  # spaces that get one machine each
    spots: list[tuple[int, Rect]] = field(default_factory=list)  # extra fire-zone candidates
    # filled in by ``to_map``
    doors: list[dict] = field(default_factory=list)
    swings: list[Rect] = field(default_factory=list)  # floor a hinge leaf sweeps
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

    def join(
        self, a: int, b: int, door: bool = True, width: float | None = None,
        within: tuple[float, float] | None = None,
    ) -> None:  # fmt: skip
        """Cut a doorway (a door closes it unless ``door=False``) through the wall between spaces.

        The spaces must face each other across one wall (``WALL`` apart) with room for the doorway,
        placed in ``within`` [m along the wall] if given. Where the wall allows, one side keeps the
        door's width of wall for a sliding leaf.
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
        if within is not None:
            lo, hi = max(lo, snap(within[0])), min(hi, snap(within[1]))
        rng = self.rng
        width = float(rng.choice(DOOR_WIDTHS)) if width is None else width
        margin = 0.3  # [m] of wall left beside the doorway
        width = min(width, math.floor((hi - lo - 2 * margin) / Q + 1e-6) * Q)  # a corridor's end
        if width < DOOR_WIDTHS[0] - 1e-9:
            raise ValueError(
                f"spaces {a} and {b} share {hi - lo:.2f} m of wall: too short for a door"
            )
        pocket = width + POCKET_SPARE  # [m] wall a sliding leaf moves into
        first, last = lo + margin, hi - margin - width  # where the doorway may start
        if hi - lo >= margin + width + pocket:
            if rng.random() < 0.5:
                last = min(last, hi - width - pocket)  # the pocket on the high side
            else:
                first = max(first, lo + pocket)
        e0 = min(snap(first + rng.uniform(0.0, max(0.0, last - first))), snap(last))
        e1 = round(e0 + width, 3)
        rect = Rect(w0, e0, w1, e1) if vertical else Rect(e0, w0, e1, w1)
        self.openings.append(Doorway(rect, a, b, vertical, lo, hi, door))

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
        inner = self.spaces[i].rect.grow(-SPAWN_INSET)
        half = min(side, inner.w, inner.h) / 2
        cx = min(max(x, inner.x0 + half), inner.x1 - half)
        cy = min(max(y, inner.y0 + half), inner.y1 - half)
        self.spawns.append(Rect(snap(cx - half), snap(cy - half), snap(cx + half), snap(cy + half)))

    def fire_spot(self, i: int, r: Rect) -> None:
        """Offer ``r`` in space ``i`` as a fire-zone candidate (besides the usual ones)."""
        self.spots.append((i, r))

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
        self.doors = [d for d in (self._door(o) for o in self.openings if o.door) if d]
        heat = [self._heat(i, "machinery") for i in self.machines[:2]]
        self.fires = fires = self._fire_zones()
        heat.append(self._radiator_near(fires[0]))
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
        for r in [s.rect for s in self.spaces] + [o.rect for o in self.openings]:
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

    def _door(self, o: Doorway) -> dict | None:
        """The door closing ``o``: a slide leaf where a pocket of wall is free beside the gap, or a
        hinge leaf swinging into a room with floor to spare; None (an open archway) if neither.

        The world's convention (``actors.Door``): a slide leaf moves ``width`` along +``yaw``;
        a hinge leaf swings counter-clockwise about its end at ``center - width / 2 * axis``.
        """
        rng = self.rng
        r = o.rect
        e0, e1 = (r.y0, r.y1) if o.vertical else (r.x0, r.x1)
        width = round(e1 - e0, 3)
        axis = math.pi / 2 if o.vertical else 0.0
        slides = []
        if o.hi - e1 >= width + POCKET_SPARE - 1e-9:
            slides.append(axis)
        if e0 - o.lo >= width + POCKET_SPARE - 1e-9:
            slides.append(axis - math.pi if o.vertical else math.pi)  # the leaf opens the other way
        hinges = []
        for i in (o.a, o.b):
            s = self.spaces[i]
            d = width + 0.1
            if o.vertical:
                west = s.rect.x1 <= r.x0 + 1e-6
                swing = Rect(r.x0 - d, e0, r.x0, e1) if west else Rect(r.x1, e0, r.x1 + d, e1)
                yaw = math.pi / 2 if west else -math.pi / 2
            else:
                south = s.rect.y1 <= r.y0 + 1e-6
                swing = Rect(e0, r.y0 - d, e1, r.y0) if south else Rect(e0, r.y1, e1, r.y1 + d)
                yaw = math.pi if south else 0.0
            ok = s.rect.clip(swing) == swing  # the space is deep enough
            ok = ok and not any(swing.overlaps(b.grow(0.1)) for b in self.obstacles)
            ok = ok and all(swing.gap(z) >= 0.3 for z in self.spawns)
            ok = ok and all(_path_gap(swing, c) >= c["size"][1] / 2 + 0.1 for c in self.carts)
            if ok:
                hinges.append((s.role == "room", yaw, swing))
        if any(h[0] for h in hinges):
            hinges = [h for h in hinges if h[0]]  # swing into a room rather than a passage
        if hinges and (not slides or rng.random() < 0.4):
            _, yaw, swing = hinges[int(rng.integers(len(hinges)))]
            kind = "hinge"
            self.swings.append(swing)
        elif slides:
            yaw, kind = slides[int(rng.integers(len(slides)))], "slide"
        else:
            return None
        mode = str(rng.choice(["schedule", "random", "open"], p=[0.7, 0.15, 0.15]))
        door = {"center": list(r.center), "yaw": yaw, "width": width, "kind": kind, "mode": mode}
        if mode == "schedule":
            period = float(rng.integers(8, 21) * 2)  # [s] 16..40
            door["period"] = period
            door["open_time"] = float(round(period * rng.uniform(0.45, 0.75)))
            door["phase"] = float(rng.integers(0, int(period)))
        elif mode == "random":
            door["toggle_rate"] = round(float(rng.uniform(0.02, 0.06)), 3)
        return door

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
        if any(_path_gap(o.rect, cart) < 0.3 for o in self.openings):
            return False
        return all(_path_gap(s, cart) >= CART_CLEAR for s in self.spawns)

    def _space_of(self, r: Rect) -> int:
        x, y = r.center
        return next(i for i, s in enumerate(self.spaces) if s.rect.contains(x, y))

    def _walk(self) -> list[list[tuple[tuple[float, float], float]]]:
        """Per space, its way points (spawn centres, doorways, overlaps with other spaces) with the
        walking distance [m] to each from the nearest spawn zone.

        Spaces are rectangles, so within one the walk between two points is straight (obstacles
        aside); Dijkstra over the way points gives the rest. The distance to a point ``p`` in space
        ``i`` is then ``min(d + |p - w| for w, d in self._walk()[i])``.
        """
        points: list[tuple[tuple[float, float], list[int]]] = []
        for z in self.spawns:
            points.append((z.center, [self._space_of(z)]))
        n_src = len(points)
        for o in self.openings:
            points.append((o.rect.center, [o.a, o.b]))
        for a, sa in enumerate(self.spaces):
            for b in range(a + 1, len(self.spaces)):
                if sa.rect.overlaps(self.spaces[b].rect):
                    points.append((sa.rect.clip(self.spaces[b].rect).center, [a, b]))
        members: list[list[int]] = [[] for _ in self.spaces]
        for k, (_, spaces) in enumerate(points):
            for i in spaces:
                members[i].append(k)
        dist = [0.0] * n_src + [math.inf] * (len(points) - n_src)
        heap = [(0.0, k) for k in range(n_src)]
        while heap:
            d, k = heapq.heappop(heap)
            if d > dist[k]:
                continue
            for i in points[k][1]:
                for m in members[i]:
                    dm = d + _dist(points[k][0], points[m][0])
                    if dm < dist[m]:
                        dist[m] = dm
                        heapq.heappush(heap, (dm, m))
        return [[(points[k][0], dist[k]) for k in members[i]] for i in range(len(self.spaces))]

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
        out = []  # a corridor: its two ends where no other space continues it (dead ends)
        if max(s.rect.w, s.rect.h) < 5.0:
            return []
        depth = min(3.0, max(s.rect.w, s.rect.h) / 3)
        for low in (True, False):
            end = _end(s.rect, low, 1.0)
            if not any(end.overlaps(o.rect) for j, o in enumerate(self.spaces) if j != i):
                out.append(_end(s.rect, low, depth).clip(s.rect.grow(-0.5)))
        return out

    def _clear(self, r: Rect) -> Rect | None:
        """``r`` less what is near doorways, carts, spawn zones and obstacles; None if too small."""
        keep_out = [o.rect.grow(DOOR_CLEAR) for o in self.openings]
        keep_out += [leg.grow(CART_CLEAR) for c in self.carts for leg in _legs(c)]
        keep_out += [z.grow(SPAWN_CLEAR) for z in self.spawns]
        keep_out += [o.grow(0.5) for o in self.obstacles + self.hot]
        if r.w < 0.6 or r.h < 0.6:
            return None
        for k in keep_out:
            r = r.minus(k)
            if r.w < 0.6 or r.h < 0.6:
                return None
        return r

    def _fire_zones(self) -> list[Rect]:
        rng = self.rng
        walk = self._walk()
        cands = []
        spots = [(i, r) for i in range(len(self.spaces)) for r in self._candidates(i)]
        for i, r in spots + self.spots:
            r = self._clear(r.clip(self.spaces[i].rect.grow(-ZONE_INSET)))
            if r is not None:
                d = min(dw + _dist(w, r.center) for w, dw in walk[i])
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

    def _radiator_near(self, fire: Rect) -> dict | None:
        """A radiator against the wall nearest ``fire``: in its space, else in one within 4 m."""
        home = self._space_of(fire)
        gaps = sorted((s.rect.gap(fire), i) for i, s in enumerate(self.spaces) if i != home)
        for i in [home] + [i for g, i in gaps if g <= 4.0]:
            heat = self._heat(i, "radiator", near=fire)
            if heat is not None:
                return heat
        return None

    def _surfaces(self, i: int) -> list[tuple[Rect, int]]:
        """What a heat source may stand against in space ``i``: its walls and its obstacles' faces,
        as (the face, a zero-width rect; the side its backing is on: 0 S, 1 N, 2 W, 3 E)."""
        s = self.spaces[i].rect
        out = [(Rect(s.x0, s.y0, s.x1, s.y0), 0), (Rect(s.x0, s.y1, s.x1, s.y1), 1),
               (Rect(s.x0, s.y0, s.x0, s.y1), 2), (Rect(s.x1, s.y0, s.x1, s.y1), 3)]  # fmt: skip
        for o in (o for o in self.obstacles if s.overlaps(o)):  # a face's backing is the box
            out += [(Rect(o.x0, o.y1, o.x1, o.y1), 0), (Rect(o.x0, o.y0, o.x1, o.y0), 1),
                    (Rect(o.x1, o.y0, o.x1, o.y1), 2), (Rect(o.x0, o.y0, o.x0, o.y1), 3)]  # fmt: skip
        return out

    def _heat(self, i: int, kind: str, near: Rect | None = None) -> dict | None:
        """A heat source against a wall or obstacle of space ``i`` (nearest ``near`` if given)."""
        rng = self.rng
        if kind == "machinery":
            long, deep = snap(rng.uniform(1.0, 1.6)), snap(rng.uniform(0.6, 0.9))
            temp, height = float(rng.integers(45, 91)), snap(rng.uniform(1.0, 1.6))
        else:
            long, deep = snap(rng.uniform(0.8, 1.4)), 0.15
            temp, height = float(rng.integers(45, 81)), snap(rng.uniform(0.5, 0.9))
        surfaces = [f for f in self._surfaces(i) if max(f[0].w, f[0].h) >= long + 0.1]
        if not surfaces:
            return None
        if near is not None:  # try the faces within 4 m of it first
            close = [f for f in surfaces if f[0].gap(near) <= 4.0]
            surfaces = close or surfaces
        best, best_gap = None, math.inf
        for _ in range(40):
            face, side = surfaces[int(rng.integers(len(surfaces)))]
            along = face.w if side < 2 else face.h
            if long > along - 0.1:
                continue
            t = snap(rng.uniform(0, along - long))
            if side < 2:  # a south/north backing: the heat source lies along x
                y0 = face.y0 if side == 0 else face.y0 - deep
                r = Rect(face.x0 + t, y0, round(face.x0 + t + long, 3), round(y0 + deep, 3))
            else:
                x0 = face.x0 if side == 2 else face.x0 - deep
                r = Rect(x0, face.y0 + t, round(x0 + deep, 3), round(face.y0 + t + long, 3))
            if not self._heat_fits(r, side, self.spaces[i].rect):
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
        return {**best.zone(), "temperature": temp, "height": height, "kind": kind}

    def _heat_fits(self, r: Rect, side: int, space: Rect) -> bool:
        """Backed by a wall or shelf, ``HEAT_FRONT`` of free floor in front (so it narrows no
        passage below that), clear of doorways, door swings, zones, other heat sources and carts."""
        f = HEAT_FRONT
        front = [Rect(r.x0, r.y1, r.x1, r.y1 + f), Rect(r.x0, r.y0 - f, r.x1, r.y0),
                 Rect(r.x1, r.y0, r.x1 + f, r.y1), Rect(r.x0 - f, r.y0, r.x0, r.y1)]  # fmt: skip
        front = front[side]
        if space.clip(front) != front or self.occupied[self._cells(front)].any():
            return False
        rows, cols = self._cells(r)
        back = [  # the row or column of cells behind it
            (slice(rows.start - 1, rows.start), cols), (slice(rows.stop, rows.stop + 1), cols),
            (rows, slice(cols.start - 1, cols.start)), (rows, slice(cols.stop, cols.stop + 1)),
        ][side]  # fmt: skip
        if not self.occupied[back].all() or self.occupied[rows, cols].any():
            return False
        if any(r.gap(o.rect) < 0.6 for o in self.openings):
            return False
        if any(r.overlaps(w) for w in self.swings):
            return False
        if any(r.gap(z) < 0.5 for z in self.spawns + self.fires + self.hot):
            return False
        return all(_path_gap(r, c) >= c["size"][1] / 2 + 0.35 for c in self.carts)


def _end(r: Rect, low: bool, depth: float) -> Rect:
    """The ``depth`` [m] long end of ``r`` along its longer side: the low (x0 / y0) or high end."""
    if r.w >= r.h:
        return Rect(r.x0, r.y0, r.x0 + depth, r.y1) if low else Rect(r.x1 - depth, r.y0, r.x1, r.y1)
    return Rect(r.x0, r.y0, r.x1, r.y0 + depth) if low else Rect(r.x0, r.y1 - depth, r.x1, r.y1)


def _legs(cart: dict) -> list[Rect]:
    """The legs of a cart's loop as (zero-width) rectangles; the loops here are axis-aligned."""
    pts = cart["path"] + cart["path"][:1]
    return [Rect(min(p[0], q[0]), min(p[1], q[1]), max(p[0], q[0]), max(p[1], q[1]))
            for p, q in zip(pts[:-1], pts[1:])]  # fmt: skip


def _path_gap(r: Rect, cart: dict) -> float:
    """[m] distance from ``r`` to the cart's loop."""
    return min(r.gap(leg) for leg in _legs(cart))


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
