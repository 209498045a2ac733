"""Layouts: one function per map kind, each laying out a ``Plan`` from a seeded generator.

A layout places rooms, corridors and halls, joins them with doorways, and adds what only it knows
about (shelves, pillars, cart loops, machinery, where the robot starts); ``Plan.to_map`` finishes
every kind the same way. Coordinates are metres, the building's outer corner at (0, 0), every space
``WALL`` in from it. The kinds differ in topology (the graph of passages), not only in size:

============  =====  ============================================================================
kind          set    topology
============  =====  ============================================================================
corridor      train  straight corridor, rooms off one side: a tree
rooms         train  a grid of rooms joined along a random spanning tree: no cycle
l_corridor    train  L-shaped corridor, rooms in the inner corner and at one end: a tree
hall          train  open hall with pillars, side rooms along one wall: a tree
storage       train  storage room, shelf rows standing out from one wall (dead-end aisles): a tree
cross         val    two corridors crossing (a four-way junction), rooms in the quadrants
z_corridor    val    Z-shaped corridor with rooms in its two inner corners: a tree with two bends
twin_halls    val    two halls joined by two corridors round a block of rooms: one cycle
ring          test   corridor loop round a core of rooms, rooms outside: one cycle
t_junction    test   T of corridors; the corner room opens onto both stem and bar: one cycle
office        test   double-loaded corridor; neighbouring offices share connecting doors: cycles
warehouse     test   free-standing rack blocks between cross aisles: a grid of cycles
u_corridor    test   U-shaped corridor round a block of rooms, one opening onto both legs: a cycle
============  =====  ============================================================================

Pillars, machines and crates are small (a robot goes round them within a few metres); the cycles
named above are the ones round walls, rack blocks and room blocks (``topology.py`` counts them).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .floorplan import WALL, Plan, Rect, snap

T = WALL
MIN_ROOM = 3.4  # [m] narrowest room


def pick(rng: np.random.Generator, lo: float, hi: float, step: float = 0.1) -> float:
    """A value in [lo, hi] [m] on a ``step`` lattice."""
    n = int(round((hi - lo) / step))
    return round(lo + step * int(rng.integers(0, n + 1)), 3)


def fit(length: float, min_len: float = MIN_ROOM) -> int:
    """How many rooms of at least ``min_len`` [m] fit side by side, walls between, in ``length``."""
    return max(1, int((length + T + 1e-9) // (min_len + T)))


def split(rng, lo: float, hi: float, n: int, min_len: float = MIN_ROOM) -> list[tuple[float, ...]]:
    """``n`` intervals of [lo, hi] with a wall between neighbours, each within 25 % of equal."""
    q = round(0.05 * 1000)  # the lattice in mm
    total = round((hi - lo) * 1000) - (n - 1) * round(T * 1000)
    weights = rng.uniform(0.75, 1.25, n)
    lengths = (np.floor(total / q * weights / weights.sum()) * q).astype(int)
    lengths[-1] = total - lengths[:-1].sum()
    if (lengths < min_len * 1000).any():
        lengths = np.full(n, total // n // q * q)
        lengths[-1] = total - lengths[:-1].sum()
    out, a = [], round(lo * 1000)
    for length in lengths:
        out.append((a / 1000, (a + int(length)) / 1000))
        a += int(length) + round(T * 1000)
    return out


def _n(rng, lo: int, hi: int) -> int:
    """An integer in [lo, hi] (``hi`` clipped to at least ``lo``)."""
    return int(rng.integers(lo, max(lo, hi) + 1))


def corridor(rng) -> Plan:
    p = Plan(rng)
    length, cw, depth = pick(rng, 16, 27), pick(rng, 1.6, 2.4), pick(rng, 3.6, 5.0)
    c = p.space(T, T, T + length, T + cw, "corridor")
    n = _n(rng, 2, min(4, fit(length, 3.6)))
    y0 = T + cw + T
    for a, b in split(rng, T, T + length, n, 3.6):
        p.join(c, p.space(a, y0, b, y0 + depth, "room"))
    p.spawn_at(c, T + 1.2, T + cw / 2)
    if cw >= 2.0:
        p.cart_loop(Rect(T + 4.0, T + cw / 2 - 0.3, T + length - 1.5, T + cw / 2 + 0.3))
    p.description = f"Straight {length:g} m corridor, {cw:g} m wide, {n} rooms along its north side"
    return p


def rooms(rng) -> Plan:
    p = Plan(rng)
    nx = _n(rng, 2, 3)
    ny = 2 if nx == 3 else _n(rng, 2, 3)
    width = pick(rng, max(10.0, 4.2 * nx), min(19.0, 6.0 * nx))
    height = pick(rng, max(8.4, 4.2 * ny), min(18.0, 6.0 * ny))
    xs, ys = split(rng, T, T + width, nx, 3.8), split(rng, T, T + height, ny, 3.8)
    ids = {(i, j): p.space(xs[i][0], ys[j][0], xs[i][1], ys[j][1], "room")
           for i in range(nx) for j in range(ny)}  # fmt: skip

    def neighbours(c):
        i, j = c
        return [c for c in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)) if c in ids]

    seen, edges = {(0, 0)}, [((0, 0), n) for n in neighbours((0, 0))]
    while len(seen) < len(ids):  # random spanning tree (Prim): every room reachable, no cycle
        a, b = edges.pop(int(rng.integers(len(edges))))
        if b not in seen:
            p.join(ids[a], ids[b])
            seen.add(b)
            edges += [(b, n) for n in neighbours(b) if n not in seen]
    p.spawn_at(ids[(0, 0)], xs[0][0] + 1.5, ys[0][0] + 1.5)
    big = max(ids.values(), key=lambda i: min(p.spaces[i].rect.w, p.spaces[i].rect.h))
    r = p.spaces[big].rect
    if big != ids[(0, 0)] and min(r.w, r.h) >= 5.0 and rng.random() < 0.6:
        p.cart_loop(r.grow(-1.3))
    p.description = f"{nx} x {ny} rooms ({width:g} x {height:g} m) joined by doors along a tree"
    return p


def l_corridor(rng) -> Plan:
    p = Plan(rng)
    lx, ly, cw = pick(rng, 13, 24), pick(rng, 11, 21), pick(rng, 1.6, 2.2)
    a = p.space(T, T, T + lx, T + cw, "corridor")  # east-west leg
    b = p.space(T + lx - cw, T, T + lx, T + ly, "corridor")  # north-south, overlapping a
    depth, y0 = pick(rng, 3.5, 5.0), T + cw + T
    inner = T + lx - cw - T
    n = _n(rng, min(3, max(1, round((inner - T) / 6.0))), min(3, fit(inner - T)))  # rooms <= ~8 m
    for k, (x0, x1) in enumerate(split(rng, T, inner, n)):
        r = p.space(x0, y0, x1, y0 + depth, "room")
        p.join(b if k == n - 1 and rng.random() < 0.5 else a, r)
    we, de = pick(rng, 3.6, 5.0), pick(rng, 3.5, 4.5)
    p.join(b, p.space(T + lx - we, T + ly + T, T + lx, T + ly + T + de, "room"))
    p.spawn_at(a, T + 1.2, T + cw / 2)
    if cw >= 2.0:
        xc = T + lx - cw / 2
        p.cart_loop(Rect(xc - 0.3, T + cw + 1.5, xc + 0.3, T + ly - 1.5))
    p.description = f"L-shaped corridor ({lx:g} m and {ly:g} m legs, {cw:g} m wide), {n + 1} rooms"
    return p


def hall(rng) -> Plan:
    p = Plan(rng)
    wh, hh = pick(rng, 14, 24), pick(rng, 10, 15)
    h = p.space(T, T, T + wh, T + hh, "hall")
    n, depth = _n(rng, 1, 3), pick(rng, 3.2, 4.2)
    span = min(wh, n * pick(rng, 3.6, 5.0) + (n - 1) * T)
    span = wh if wh - span < 3.0 else span  # no sliver of outside beside the rooms
    x0 = T if rng.random() < 0.5 else T + wh - span
    for a, b in split(rng, x0, x0 + span, n, 3.4):
        p.join(h, p.space(a, T + hh + T, b, T + hh + T + depth, "room"))
    cols: list[float] = []
    if rng.random() < 0.75:  # a grid of pillars, 2.5 m or more from the walls
        sx, sy, half = pick(rng, 4.0, 6.0), pick(rng, 4.0, 6.0), float(rng.choice([0.2, 0.25, 0.3]))
        cols = list(np.arange(T + 2.5, T + wh - 2.5 + 1e-9, sx))
        rows_ = list(np.arange(T + 2.5, T + hh - 2.5 + 1e-9, sy))
        for x in cols:
            for y in rows_:
                p.obstacle(snap(x) - half, snap(y) - half, snap(x) + half, snap(y) + half)
    k = len(cols) // 2
    x_lo = (cols[k - 1] + cols[k]) / 2 if len(cols) >= 2 else T + wh / 2
    p.cart_loop(Rect(x_lo, T + 1.2, T + wh - 1.2, T + hh - 1.2))
    p.spawn_at(h, T + 1.5, T + hh / 2)
    pillars = f", {len(p.obstacles)} pillars" if p.obstacles else ""
    p.description = f"Open {wh:g} x {hh:g} m hall{pillars}, {n} side rooms along its north wall"
    return p


def storage(rng) -> Plan:
    p = Plan(rng)
    ws, hs = pick(rng, 14, 21), pick(rng, 10, 15)
    s = p.space(T, T, T + ws, T + hs, "hall")
    main, shelf, aisle = pick(rng, 2.8, 3.4), pick(rng, 0.8, 1.2), pick(rng, 1.6, 2.2)
    x, n_shelves = T + aisle, 0
    while x + shelf + aisle <= T + ws + 1e-9:  # shelf rows standing out from the north wall
        p.obstacle(x, T + main, x + shelf, T + hs)
        p.fire_spot(s, Rect(x - aisle, T + main, x, T + hs))  # the aisle west of the row
        x, n_shelves = round(x + shelf + aisle, 3), n_shelves + 1
    wo, ho = pick(rng, 3.5, 4.5), pick(rng, 3.6, min(6.0, hs))
    p.join(s, p.space(T + ws + T, T, T + ws + T + wo, T + ho, "room"))  # the office
    n_pallets, x = 0, T + 2.6 + pick(rng, 0.0, 1.0)
    while n_pallets < 4:  # pallets against the south wall, between the spawn and the cart
        w, d = pick(rng, 0.8, 1.2), pick(rng, 0.8, 1.0)
        if x + w > T + 0.45 * ws:
            break
        p.obstacle(x, T, x + w, T + d)
        x, n_pallets = round(x + w + pick(rng, 1.0, 2.5), 3), n_pallets + 1
    for _ in range(int(rng.integers(1, 3))):
        p.machine_in(s)
    p.cart_loop(Rect(T + 0.5 * ws, T + main / 2 - 0.3, T + ws - 1.2, T + main / 2 + 0.3))
    p.spawn_at(s, T + 1.5, T + main / 2)
    p.description = (
        f"{ws:g} x {hs:g} m storage: {n_shelves} shelf rows off the north wall, "
        f"{n_pallets} pallets, machinery, an office"
    )
    return p


def cross(rng) -> Plan:
    p = Plan(rng)
    w, h, cw = pick(rng, 16, 26), pick(rng, 14, 22), pick(rng, 1.6, 2.2)
    xv = snap(T + (w - 2 * T - cw) / 2 + pick(rng, -2, 2))
    yh = snap(T + (h - 2 * T - cw) / 2 + pick(rng, -2, 2))
    hz = p.space(T, yh, w - T, yh + cw, "corridor")
    vt = p.space(xv, T, xv + cw, h - T, "corridor")
    quadrants = [
        (T, xv - T, T, yh - T), (xv + cw + T, w - T, T, yh - T),
        (T, xv - T, yh + cw + T, h - T), (xv + cw + T, w - T, yh + cw + T, h - T),
    ]  # fmt: skip
    n_rooms = 0
    for x0, x1, y0, y1 in quadrants:
        for a, b in split(rng, x0, x1, _n(rng, 1, min(2, fit(x1 - x0)))):
            r = p.space(a, y0, b, y1, "room")
            by_vt = abs(b - (xv - T)) < 1e-6 or abs(a - (xv + cw + T)) < 1e-6
            p.join(vt if by_vt and rng.random() < 0.5 else hz, r)
            n_rooms += 1
    p.spawn_at(hz, T + 1.2, yh + cw / 2)
    p.description = f"Two corridors crossing in a {w:g} x {h:g} m floor, {n_rooms} rooms"
    return p


def z_corridor(rng) -> Plan:
    p = Plan(rng)
    w, h, cw = pick(rng, 18, 27), pick(rng, 11, 18), pick(rng, 1.6, 2.2)
    xm = snap(T + pick(rng, 0.35, 0.65, 0.01) * (w - 2 * T - cw))
    low = p.space(T, T, xm + cw, T + cw, "corridor")
    mid = p.space(xm, T, xm + cw, h - T, "corridor")
    high = p.space(xm, h - T - cw, w - T, h - T, "corridor")
    d1, d2 = pick(rng, 3.5, 5.0), pick(rng, 3.5, 5.0)
    west = split(rng, T, xm - T, _n(rng, 1, min(3, fit(xm - 2 * T))))
    for k, (a, b) in enumerate(west):
        r = p.space(a, T + cw + T, b, T + cw + T + d1, "room")
        p.join(mid if k == len(west) - 1 and rng.random() < 0.5 else low, r)
    east = split(rng, xm + cw + T, w - T, _n(rng, 1, min(3, fit(w - 2 * T - xm - cw))))
    for k, (a, b) in enumerate(east):
        r = p.space(a, h - 2 * T - cw - d2, b, h - 2 * T - cw, "room")
        p.join(mid if k == 0 and rng.random() < 0.5 else high, r)
    p.spawn_at(low, T + 1.2, T + cw / 2)
    if cw >= 2.0:
        xc = xm + cw / 2
        p.cart_loop(Rect(xc - 0.3, T + cw + 1.5, xc + 0.3, h - T - cw - 1.5))
    n = len(west) + len(east)
    p.description = f"Z-shaped corridor ({cw:g} m wide) in a {w:g} x {h:g} m floor, {n} rooms"
    return p


def twin_halls(rng) -> Plan:
    p = Plan(rng)
    w1, w2, hh = pick(rng, 5, 8), pick(rng, 5, 8), pick(rng, 10, 16)
    lc, cw = pick(rng, 6, 12), pick(rng, 1.6, 2.2)
    west = p.space(T, T, T + w1, T + hh, "hall")
    x0 = T + w1 + T
    x1 = x0 + lc
    east = p.space(x1 + T, T, x1 + T + w2, T + hh, "hall")
    south = p.space(x0, T, x1, T + cw, "corridor")
    north = p.space(x0, T + hh - cw, x1, T + hh, "corridor")
    for hall_, c in ((west, south), (east, south), (west, north), (east, north)):
        p.join(hall_, c)
    n = _n(rng, 1, min(3, fit(lc)))
    for a, b in split(rng, x0, x1, n):
        r = p.space(a, T + cw + T, b, T + hh - cw - T, "room")
        p.join(south if rng.random() < 0.5 else north, r)
    p.spawn_at(west, T + w1 / 2, T + hh / 2)
    if w2 >= 6.0:
        p.cart_loop(p.spaces[east].rect.grow(-1.2))
    p.description = f"Two halls ({w1:g} and {w2:g} m wide) joined by two corridors round {n} rooms"
    return p


def ring(rng) -> Plan:
    p = Plan(rng)
    w, cw = pick(rng, 16, 27), pick(rng, 1.8, 2.4)
    ds, dn, hr = pick(rng, 3.5, 4.5), pick(rng, 3.5, 4.5), pick(rng, 9.0, 13.0)
    yr0 = T + ds + T
    yr1 = yr0 + hr
    bottom = p.space(T, yr0, w - T, yr0 + cw, "corridor")
    top = p.space(T, yr1 - cw, w - T, yr1, "corridor")
    p.space(T, yr0, T + cw, yr1, "corridor")
    p.space(w - T - cw, yr0, w - T, yr1, "corridor")
    core = Rect(T + cw + T, yr0 + cw + T, w - 2 * T - cw, yr1 - cw - T)
    n_core = _n(rng, 1, min(2, fit(core.w)))
    for a, b in split(rng, core.x0, core.x1, n_core):
        p.join(bottom if rng.random() < 0.5 else top, p.space(a, core.y0, b, core.y1, "room"))
    n_max = min(5, fit(w - 2 * T, 4.0))
    south, north = [], []
    for a, b in split(rng, T, w - T, _n(rng, 2, n_max), 4.0):
        south.append(p.space(a, T, b, T + ds, "room"))
        p.join(bottom, south[-1])
    for a, b in split(rng, T, w - T, _n(rng, 2, n_max), 4.0):
        north.append(p.space(a, yr1 + T, b, yr1 + T + dn, "room"))
        p.join(top, north[-1])
    r0 = p.spaces[south[0]].rect
    p.spawn_at(south[0], r0.x0 + 1.5, r0.y0 + 1.5)
    p.cart_loop(core.grow(T + 0.45))
    n = n_core + len(south) + len(north)
    p.description = f"Corridor loop ({cw:g} m wide) round {n_core} core rooms, {n} rooms in all"
    return p


def t_junction(rng) -> Plan:
    p = Plan(rng)
    lb, cw, ls = pick(rng, 18, 27), pick(rng, 1.6, 2.2), pick(rng, 8, 13)
    yb = T + ls
    bar = p.space(T, yb, T + lb, yb + cw, "corridor")
    xs = snap(T + lb / 2 - cw / 2 + pick(rng, -2, 2))
    stem = p.space(xs, T, xs + cw, yb + cw, "corridor")  # overlaps the bar
    dn, y0 = pick(rng, 3.5, 4.5), yb + cw + T
    north = split(rng, T, T + lb, _n(rng, 3, min(5, fit(lb, 4.0))), 4.0)
    for a, b in north:
        p.join(bar, p.space(a, y0, b, y0 + dn, "room"))
    dsw, dse, y1 = pick(rng, 3.5, 5.0), pick(rng, 3.5, 5.0), yb - T
    west = split(rng, T, xs - T, _n(rng, 1, min(2, fit(xs - 2 * T, 3.6))), 3.6)
    for k, (a, b) in enumerate(west):
        r = p.space(a, y1 - dsw, b, y1, "room")
        if k < len(west) - 1:
            p.join(bar, r)
        else:  # the corner room opens onto both, doors apart: a cycle round its corner
            p.join(bar, r, within=(a, (a + b) / 2 + 0.5))
            p.join(stem, r, within=(y1 - dsw, y1 - dsw / 2 + 0.5))
    east = split(rng, xs + cw + T, T + lb, _n(rng, 1, min(2, fit(lb - xs - cw, 3.6))), 3.6)
    for a, b in east:
        p.join(bar, p.space(a, y1 - dse, b, y1, "room"))
    p.spawn_at(stem, xs + cw / 2, T + 1.2)
    if cw >= 2.0:
        p.cart_loop(Rect(T + 1.5, yb + cw / 2 - 0.3, T + lb - 1.5, yb + cw / 2 + 0.3))
    n = len(north) + len(west) + len(east)
    p.description = f"T junction: {lb:g} m bar, {ls:g} m stem, {n} rooms, a corner room on both"
    return p


def office(rng) -> Plan:
    p = Plan(rng)
    length, cw = pick(rng, 18, 27), pick(rng, 1.6, 2.2)
    ds, dn = pick(rng, 3.5, 4.8), pick(rng, 3.5, 4.8)
    yc = T + ds + T
    c = p.space(T, yc, T + length, yc + cw, "corridor")
    n_max = min(6, fit(length, 3.6))
    south = [p.space(a, T, b, T + ds, "room")
             for a, b in split(rng, T, T + length, _n(rng, 3, n_max), 3.6)]  # fmt: skip
    north = [p.space(a, yc + cw + T, b, yc + cw + T + dn, "room")
             for a, b in split(rng, T, T + length, _n(rng, 3, n_max), 3.6)]  # fmt: skip
    for r in south + north:
        p.join(c, r)
    pairs = list(zip(south, south[1:])) + list(zip(north, north[1:]))
    n_links = _n(rng, 1, 2)
    for k in rng.choice(len(pairs), n_links, replace=False):
        a, b = pairs[k]  # a connecting door away from the corridor: a cycle through both offices
        ra = p.spaces[a].rect
        far = (ra.y0, ra.y0 + ra.h / 2 + 0.5) if a in south else (ra.y1 - ra.h / 2 - 0.5, ra.y1)
        p.join(a, b, within=far)
    p.spawn_at(c, T + 1.2, yc + cw / 2)
    if cw >= 2.0:
        p.cart_loop(Rect(T + 4.0, yc + cw / 2 - 0.3, T + length - 1.5, yc + cw / 2 + 0.3))
    p.description = (
        f"Office floor: {length:g} m corridor, {len(south) + len(north)} offices on both sides, "
        f"{n_links} connecting doors"
    )
    return p


def warehouse(rng) -> Plan:
    p = Plan(rng)
    ww, hw = pick(rng, 18, 25), pick(rng, 14, 20)
    h = p.space(T, T, T + ww, T + hw, "hall")
    bw, bh, aisle = pick(rng, 2.4, 4.0), pick(rng, 1.6, 2.4), pick(rng, 2.0, 2.4)
    nx = min(5, int((ww - aisle) // (bw + aisle)))
    ny = min(4, int((hw - aisle - 1.0) // (bh + aisle)))
    gx, gy = nx * bw + (nx - 1) * aisle, ny * bh + (ny - 1) * aisle
    x0, y0 = snap(T + (ww - gx) / 2), snap(T + (hw - gy) / 2)
    blocks = {}
    for i in range(nx):
        for j in range(ny):
            bx, by = round(x0 + i * (bw + aisle), 3), round(y0 + j * (bh + aisle), 3)
            blocks[i, j] = Rect(bx, by, round(bx + bw, 3), round(by + bh, 3))
            p.obstacle(bx, by, bx + bw, by + bh)
            p.fire_spot(h, Rect(bx, by + bh, bx + bw, by + bh + aisle))  # the aisle north of it
    wo, do = pick(rng, 4.0, 6.0), pick(rng, 3.0, 4.0)
    p.join(h, p.space(T, T + hw + T, T + wo, T + hw + T + do, "room"))
    for _ in range(int(rng.integers(1, 3))):
        p.machine_in(h)
    p.cart_loop(blocks[nx - 1, ny - 1].grow(0.6))  # a forklift round the block farthest from spawn
    if nx >= 3 and rng.random() < 0.5:
        p.cart_loop(blocks[0, ny - 1].grow(0.6))
    p.spawn_at(h, T + 1.2, T + 1.2)
    p.description = f"{ww:g} x {hw:g} m warehouse: {nx} x {ny} rack blocks between cross aisles"
    return p


def u_corridor(rng) -> Plan:
    p = Plan(rng)
    cw, ly, wi = pick(rng, 1.6, 2.2), pick(rng, 14, 24), pick(rng, 4.0, 7.0)
    west = p.space(T, T, T + cw, T + ly, "corridor")
    xe = T + cw + T + wi + T
    east = p.space(xe, T, xe + cw, T + ly, "corridor")
    p.space(T, T, xe + cw, T + cw, "corridor")  # the bottom of the U, overlapping both legs
    y0 = T + cw + T
    inner = split(rng, y0, T + ly, _n(rng, 2, min(4, fit(ly - cw - T))))
    through = int(rng.integers(len(inner)))
    for k, (a, b) in enumerate(inner):
        r = p.space(T + cw + T, a, xe - T, b, "room")
        if k == through:  # opens onto both legs: a cycle
            p.join(west, r)
            p.join(east, r)
        else:
            p.join(west if rng.random() < 0.5 else east, r)
    de = pick(rng, 3.5, 5.0)
    outer = split(rng, T, T + ly, _n(rng, 2, min(4, fit(ly, 4.0))), 4.0)
    for a, b in outer:
        p.join(east, p.space(xe + cw + T, a, xe + cw + T + de, b, "room"))
    p.spawn_at(west, T + cw / 2, T + ly - 1.2)
    if cw >= 2.0:
        xc = xe + cw / 2
        p.cart_loop(Rect(xc - 0.3, T + cw + 1.5, xc + 0.3, T + ly - 1.5))
    n = len(inner) + len(outer)
    p.description = (
        f"U-shaped corridor ({ly:g} m legs, {cw:g} m wide), {n} rooms, {len(inner)} inside"
    )
    return p


LAYOUTS: dict[str, Callable[[np.random.Generator], Plan]] = {
    "corridor": corridor, "rooms": rooms, "l_corridor": l_corridor, "hall": hall,
    "storage": storage, "cross": cross, "z_corridor": z_corridor, "twin_halls": twin_halls,
    "ring": ring, "t_junction": t_junction, "office": office, "warehouse": warehouse,
    "u_corridor": u_corridor,
}  # fmt: skip
