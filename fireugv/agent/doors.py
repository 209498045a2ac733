"""Doors the map holds shut: a way through a passage seen open before, or a place to watch for one.

A door the LiDAR only saw shut is a wall in the SLAM occupancy grid, and a room behind it is closed
off: no plan reaches the fire in it and no frontier leads there. ``DoorSearch`` is what the frontier
searcher (``fireugv.agent.frontier_baseline``) does then, on its coarse planning grid:

1. **Passages** (``passage_cost``). A blocked cell that was seen surely free for ``SURE_STEPS``
   steps before (a door that closed, a cart that stopped) and the inflation round it cost
   ``transient_cost``; other blocked cells are walls. Unknown cells cost ``unknown_cost`` within
   ``unknown_reach`` of known floor (by a way round the blocked cells) and are closed beyond it:
   no plan round the outside of the building through space never seen.
2. **Wait at a passage.** Where the cheapest plan enters a passage, the robot faces it and waits
   ``door_wait`` steps for it to open; one that stays shut is held closed for ``door_retry`` steps
   (within ``door_radius`` of it) and the plan goes elsewhere.
3. **Watch** (``watch_point``). With no way at all, the robot goes where its 360 deg LiDAR sees the
   most wall with unseen space behind it (weighted toward the goal), within ``watch_range``, per
   second of driving there and waiting: a door in that wall that opens is mapped free and becomes
   a way. It turns on the spot there for ``watch_wait`` steps (the camera sweeps the room too);
   the walls it watched are not watched again for ``watch_memory`` steps.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ..config import HeuristicConfig
from ..geometry import wrap_angle
from ..grid import GridSpec, block_all
from ..types import Action, Belief
from .astar import distance_field, path_to
from .viewpoints import view_gain, visible_cells

SURE_FREE_U8, SURE_STEPS = 40, 6  # a cell seen at most this occupied this many steps was free
WATCH_RAYS = 48
GOAL_SCALE = 8.0  # [m] a watched wall this far from the fire counts half


def passage_cost(cfg: HeuristicConfig, blocked, raw, unknown, seen_free, held, spec: GridSpec):
    """(H, W) per-cell cost over (a window of) the planning grid, ``inf`` where closed: known free 1,
    unknown near known floor ``unknown_cost``, passages ``transient_cost`` (section 1 above).

    ``blocked``: the inflated blocked cells; ``raw``: the occupied ones; ``unknown``; ``seen_free``:
    cells seen surely free ``SURE_STEPS`` steps; ``held``: passages held closed (all bool)."""
    free = (~blocked & ~unknown).astype(np.uint8)
    open_unknown = (unknown & ~blocked).astype(np.uint8)
    near = free.copy()
    for _ in range(int(round(cfg.unknown_reach / spec.resolution))):  # a geodesic dilation
        near = cv2.dilate(near, np.ones((3, 3), np.uint8)) & (open_unknown | free)
    cost = np.where(unknown, np.inf, 1.0)
    cost[unknown & near.astype(bool)] = cfg.unknown_cost
    r = int(math.ceil(cfg.inflate / spec.resolution))
    disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
    transient = raw & seen_free & ~held
    hard = cv2.dilate((raw & ~transient).astype(np.uint8), disk).astype(bool)
    soft = blocked & cv2.dilate(transient.astype(np.uint8), disk).astype(bool) & ~hard
    cost[blocked] = np.inf
    cost[soft] = cfg.transient_cost
    return cost


def watch_targets(raw, unknown, goal_xy, spec: GridSpec) -> np.ndarray:
    """(H, W) float32: the floor in front of walls with unseen space behind them (what a door
    opening would show), weighted ``1 / (1 + (d / 3 m)^2)`` by distance ``d`` to ``goal_xy``
    (a fire) when given, else 1."""
    beyond = cv2.dilate(unknown.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    walls = raw & beyond
    front = cv2.dilate(walls.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    front &= ~raw & ~unknown
    w = front.astype(np.float32)
    if goal_xy is not None and front.any():
        rr, cc = np.nonzero(front)
        xy = spec.cell_to_world(np.stack([rr, cc], axis=1))
        d = np.hypot(xy[:, 0] - goal_xy[0], xy[:, 1] - goal_xy[1])
        w[rr, cc] = 1.0 / (1.0 + (d / GOAL_SCALE) ** 2)
    return w


def watch_point(cfg: HeuristicConfig, targets, raw, dist, spec: GridSpec, spacing: float = 0.5):
    """(row, col, gain) of the best place to watch from, or None: reachable cells (finite ``dist``
    [cells]) on a lattice, scored by the target weight a 360 deg ray cast over ``raw`` reaches
    within ``watch_range`` per second of driving there and waiting ``watch_wait`` steps."""
    step = max(1, int(round(spacing / spec.resolution)))
    lattice = np.zeros(dist.shape, dtype=bool)
    lattice[::step, ::step] = True
    rr, cc = np.nonzero(lattice & np.isfinite(dist) & ~raw)
    if not len(rr) or not targets.any():
        return None
    pts = spec.cell_to_world(np.stack([rr, cc], axis=1))
    fov = 2.0 * math.pi * (1.0 - 1.0 / WATCH_RAYS)
    gain = view_gain(raw, targets, spec, pts, cfg.watch_range, fov, WATCH_RAYS)[:, 0]
    time = dist[rr, cc] * spec.resolution / cfg.speed + cfg.watch_wait * cfg.step_time
    k = int(np.argmax(gain / time))
    if gain[k] <= 0.0:
        return None
    return int(rr[k]), int(cc[k]), float(gain[k])


class DoorSearch:
    """Passages and watch points for one episode (``reset`` between episodes)."""

    def __init__(self, cfg: HeuristicConfig):
        self.cfg = cfg
        self.reset()

    def reset(self) -> None:
        self.seen_free: np.ndarray | None = None  # per planning cell: steps seen surely free
        self.held_until: np.ndarray | None = None  # per planning cell: passage held closed until
        self.watched_until: np.ndarray | None = None  # per planning cell: wall watched until
        self.target: tuple[str, tuple[float, float]] | None = None  # ("door" | "watch", (x, y))
        self.steps = 0  # steps on the current target (driving there and waiting)
        self.waited = 0  # ... of which waiting at it
        self._occluder: np.ndarray | None = None  # the walls a watch point's view was cast over

    def remember(self, b: Belief, k: int) -> None:
        """Count, per planning cell (k x k belief cells), the steps it was seen surely free."""
        sure = block_all(b.occupancy <= SURE_FREE_U8, k)
        if self.seen_free is None or self.seen_free.shape != sure.shape:
            self._grids(sure.shape)
        np.minimum(self.seen_free + sure, SURE_STEPS, out=self.seen_free, where=sure)

    def plan(self, blocked, raw, unknown, spec: GridSpec, start, goal, t: int, goal_xy=None):
        """Cells (row, col) of the planning grid from ``start`` to a ``goal`` cell through
        passages, or to a watch point; [] when there is neither. Sets ``target`` to the passage
        the path enters (``"door"``), the watch point (``"watch"``), or None (no wait on the way)."""
        if self.seen_free is None or self.seen_free.shape != blocked.shape:
            self._grids(blocked.shape)
        rr, cc = np.nonzero(~unknown | goal)  # the known map, the start and the goal, a margin
        m = int(round(3.0 / spec.resolution))
        r0, r1 = max(min(rr.min(), start[0]) - m, 0), max(rr.max(), start[0]) + m + 1
        c0, c1 = max(min(cc.min(), start[1]) - m, 0), max(cc.max(), start[1]) + m + 1
        win, local = (slice(r0, r1), slice(c0, c1)), (start[0] - r0, start[1] - c0)
        wspec = GridSpec(spec.origin_x + c0 * spec.resolution, spec.origin_y + r0 * spec.resolution,
                         spec.resolution, c1 - c0, r1 - r0)  # fmt: skip
        cost = passage_cost(self.cfg, blocked[win], raw[win], unknown[win],
                            self.seen_free[win] >= SURE_STEPS, self.held_until[win] > t, wspec)  # fmt: skip
        dist, pred = distance_field(cost, local)
        reach = np.where(goal[win], dist, np.inf)
        g = np.unravel_index(int(np.argmin(reach)), reach.shape)
        if np.isfinite(reach[g]):
            cells = [(int(r) + r0, int(c) + c0) for r, c in path_to(pred, local, g)]
            crossing = next((rc for rc in cells[1:] if blocked[rc]), None)
            if crossing is None:
                self.target = None
            else:
                self._aim("door", tuple(spec.cell_to_world(np.array(crossing))))
            return cells
        if self.target is not None and self.target[0] == "watch":  # keep the watch point chosen
            (wr, wc), inside = wspec.world_to_cell(np.array(self.target[1]))
            if inside and np.isfinite(dist[wr, wc]):
                return [(int(r) + r0, int(c) + c0) for r, c in path_to(pred, local, (wr, wc))]
        targets = watch_targets(raw[win], unknown[win], goal_xy, wspec)
        targets[self.watched_until[win] > t] = 0.0
        best = watch_point(self.cfg, targets, raw[win], dist, wspec)
        if best is None:
            self.target = None
            return []
        self._aim("watch", tuple(wspec.cell_to_world(np.array(best[:2]))))
        self._occluder = raw
        return [(int(r) + r0, int(c) + c0) for r, c in path_to(pred, local, best[:2])]

    def _grids(self, shape) -> None:
        self.seen_free = np.zeros(shape, np.uint8)
        self.held_until = np.zeros(shape, np.int64)
        self.watched_until = np.zeros(shape, np.int64)

    def _aim(self, kind: str, point: tuple[float, float]) -> None:
        same = (self.target is not None and self.target[0] == kind
                and math.dist(point, self.target[1]) <= self.cfg.door_radius)  # fmt: skip
        if not same:
            self.steps, self.waited = 0, 0
        self.target = (kind, point)

    def act(self, pose, t: int, spec: GridSpec) -> int | None:
        """At the target: the waiting action (face a passage and IDLE; turn on the spot at a watch
        point); None while on the way. Gives a target up when its wait is over (or it was not
        reached in 100 steps more than the wait): a passage is held closed, a watch's walls are
        marked watched."""
        c = self.cfg
        kind, (x, y) = self.target
        wait, reach = (c.door_wait, c.door_reach) if kind == "door" else (c.watch_wait, 0.3)
        self.steps += 1
        near = math.hypot(x - pose.x, y - pose.y) <= reach
        self.waited += near
        if self.waited >= wait or self.steps >= wait + 100:
            self._give_up(kind, (x, y), t, spec)
            return None
        if not near:
            return None
        if kind == "watch":
            return int(Action.TURN_LEFT)
        bearing = wrap_angle(math.atan2(y - pose.y, x - pose.x) - pose.yaw)
        if abs(bearing) > c.aim_tol:
            return int(Action.TURN_LEFT if bearing > 0 else Action.TURN_RIGHT)
        return int(Action.IDLE)

    def _give_up(self, kind: str, point, t: int, spec: GridSpec) -> None:
        c = self.cfg
        (r, col), _ = spec.world_to_cell(np.array(point))
        if kind == "door":
            rad = int(math.ceil(c.door_radius / spec.resolution))
            mask = np.zeros(self.held_until.shape, np.uint8)
            cv2.circle(mask, (int(col), int(r)), rad, 1, -1)
            self.held_until[mask.astype(bool)] = t + c.door_retry
        else:
            seen = visible_cells(self._occluder, spec, point, 0.0, c.watch_range, 2.0 * math.pi,
                                 WATCH_RAYS)  # fmt: skip
            self.watched_until.flat[seen] = t + c.watch_memory
        self.target, self.steps, self.waited = None, 0, 0
