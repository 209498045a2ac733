"""The paper's heuristic baseline: A* on the SLAM occupancy grid toward the hottest detection,
frontier exploration while there is none (``HeuristicConfig.search = "frontier"``, the default).

On the robot's own belief (occupancy and heat grids, estimated pose — what the DQN sees, before
cropping), each step:

1. goal: the hottest heat-grid cell over ``heat_threshold``; with none, the nearest frontier (a
   known-free cell next to unknown space) or, where the belief tracks it, the nearest known-free
   floor the camera has not looked at (LiDAR maps a room through its doorway long before the
   camera sees into it): frontier exploration;
2. plan: A* (8-connected, octile heuristic) on a coarse grid, occupied cells inflated by the robot
   radius plus a margin; unknown space is traversable at a cost; replanned every ``replan_every``
   steps, when the goal moves, or when the path ahead turns occupied (a cart, a closing door).
   A fire's goal is the floor within reach of it that a straight line joins to it through the
   LiDAR map (``fire_sight``), not the floor across a wall from it;
3. act: spray when the goal is a fire within reach, ahead and in sight (for ``spray_patience``
   steps at most: then that fire is taken for out and its leftover heat is no goal); else turn
   toward the farthest point of the path (within 2.5 m of it) that a straight line reaches through the
   inflated grid, or drive forward when facing it; after a collision, turn away first.

Doors (``HeuristicConfig.doors``, ``off`` in the ``paper`` preset): a shut door is wall to the LiDAR,
so where the belief marks door leaves the camera has seen (``Belief.passable``), their blocked
cells are passable at ``transient_cost`` and a door with unknown space behind it is a frontier
too. In front of a shut one on its path the robot waits (IDLE) for ``door_wait`` steps, backing
off first to ``RETREAT_TO`` from its leaf (a hinge leaf does not swing onto it); then that door
counts as wall for ``door_retry`` steps and the plan goes elsewhere, or, with nowhere else to go,
every hold is dropped and it waits there again. Toward a fire in the heat belief it plans through
the door leaves every time (``fire_doors``): the LiDAR map's way round through unknown cells meets
walls the fire's room was closed by.

Where even the plan through the door leaves finds no way out of the robot's part of the map (a
shut leaf seen only in part: its unseen rest and inflation close the doorway), the door cells grow
along the LiDAR's occupied line of the leaf (``leaf_extent``, ``door_leaves``) for
``SEALED_STEPS``, instead of the robot turning in place.

Steering (``clear_heading``): with the front blocked it turns toward the clear heading nearest
the target's bearing (a robot in a doorway does not spin round to the way it came), and it drives
on past a jamb before it turns toward a target that one turn would put the jamb in front of.
Standing inside the inflation, the raw-free cells within it round the robot are free for the plan
(``exit_ring``), so there is a path out. The front check stops at the latest scan's returns too
(``scan_front``, ``Belief.scan``): the map's log-odds hold a moving cart's rear face free.

A frontier borders space no LiDAR beam has reached (``frontier_seen``, ``Belief.seen``): the cells
a cart leaves behind pass through the map's unknown band on their way from occupied to free, and
as frontiers they drew the robot along behind the cart.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import NamedTuple

import cv2
import numpy as np

from ..config import HeuristicConfig, heuristic_preset
from ..errors import ConfigError
from ..geometry import along_path, wrap_angle
from ..grid import GridSpec, block_all, block_any, block_occupancy
from ..types import Action, Belief
from .astar import astar
from .viewpoints import clear_lines

FIRE_AHEAD = 0.3
"""[m] on the last stretch to a fire (``spray_distance: surface``) the front check looks this far
past the robot's edge, not ``FRONT_AHEAD``: it stops 0.3 m from the fire's base, within
``spray_reach`` of its near surface, where the full check stopped it 0.45 m off, just out of it"""
SWING_SPINS = 16
"""[steps] escape turns without three steps forward in between, with a door leaf in the way: the
robot stands in the leaf's swing (the door waits for it, it for the door); the leaf is held as
wall so the plan leads out"""
LAST_STRETCH = 0.6
"""[m] within ``spray_reach`` plus this of a fire in sight, the robot drives straight at it"""
FIRE_BASE = 0.45
"""[m] occupied cells this close to a fire's middle are its own solid base (fire radii are
0.2-0.4 m), not a wall between it and the robot (``fire_sight``)"""
NEAR_SURFACE_RADIUS = 0.5
"""[m] hot cells this close to the hottest one are the same fire (``spray_distance: surface``)"""
ROBOT_FRONT = 0.26
"""[m] the robot's front edge ahead of its centre, where the swept path starts"""
TURN_STEP = 0.3
"""[rad] one TURN action: the robot's 1.2 rad/s over a 0.25 s control step"""
CLEAR_AHEAD_BEARING = math.radians(60)
"""[rad] ``clear_heading``: with the target within this bearing, the robot drives on where turning
toward it would put a wall in its swept path (forward still gains on it)"""
ESCAPE_SCAN = math.ceil(math.pi / TURN_STEP)
"""[turns] ``clear_heading``: the headings scanned each side for a clear swept path (each side's
half turn)"""
SEALED_STEPS = 60
"""[steps] ``leaf_extent``: how long the grown door leaves stand in for the camera's once no plan
found a way (then a plan on the camera's leaves is tried again)"""
DOOR_MODES = ("off", "fallback", "always")
"""``HeuristicConfig.doors``: how the frontier search uses the door leaves the camera saw"""
CHOICES = {"doors": DOOR_MODES, "fire_choice": ("nearest", "hottest"), "spray_distance": ("surface", "hottest")}
"""the string fields of ``HeuristicConfig`` this policy reads, and their values"""
DOOR_HOLD_GROW = 0.2
"""[m] a door waited on in vain: the leaf cells ahead, grown by this, count as wall while it is held"""
SWING_CLEAR = 1.4
"""[m] closer than this to a shut door leaf it waits for, the robot first backs off to
``RETREAT_TO``: a hinge leaf's edge sweeps a quarter circle as wide as the leaf (at most 1.1 m)
round its hinge, and the leaf stops where it would touch the robot (radius 0.25 m), so a robot
nearer the hinge than 1.35 m keeps the door shut"""
RETREAT_TO = 1.7
"""[m] ... to known-free floor this far from the leaf: 0.3 m past ``SWING_CLEAR``, more than the
0.25 m within which a path point counts as reached (a retreat shorter than that left the robot
turning in place where it stood)"""
DOOR_STANDOFF = 1.9
"""[m] path length short of a shut door's leaf where the robot waits: one 0.2 m step past
``RETREAT_TO``, so a robot driving up to a door stops out of a hinge leaf's swing (a door does
not swing onto the robot, it waits for it instead)"""


class _Grids(NamedTuple):
    """The planning grid of one plan (``FrontierBaseline._grids``)."""

    blocked: np.ndarray  # inflated obstacles, the robot's own ring freed
    unknown: np.ndarray
    spec: GridSpec
    door: np.ndarray  # door-leaf cells planned through (all False without doors)
    soft: np.ndarray | None  # their inflation, passable at ``transient_cost``
    raw: np.ndarray  # obstacles before inflation (door cells left out)


class FrontierBaseline:
    """``act(obs, belief) -> action``; the observation itself is not needed (same inputs, uncropped)."""

    name = "astar"

    def __init__(self, cfg: HeuristicConfig | None = None):
        self.cfg = cfg or heuristic_preset("default")
        for name, allowed in CHOICES.items():
            if getattr(self.cfg, name) not in allowed:
                raise ConfigError(f"heuristic.{name}: {getattr(self.cfg, name)!r}, expected one of {', '.join(allowed)}")
        self.reset()

    def reset(self) -> None:
        self.path: list[tuple[float, float]] = []
        self._sight_grid = None
        self.goal: tuple[float, float] | None = None
        self.goal_is_fire = False
        self.age = 0
        self.last_pose = None
        self.stuck = 0
        self.bumps: list[tuple[float, float, int]] = []  # (x, y, expiry step): felt, not mapped
        self.t = 0
        self.escape = 0  # turn direction (+1 left, -1 right) while getting the front clear, else 0
        self.escape_steps = 0
        self.spray_target: tuple[float, float] | None = None
        self.spray_steps = 0
        self.put_out: list[tuple[float, float]] = []  # fires taken for out (``spray_patience``)
        self.held_until = None  # per belief cell: the step until which its door counts as wall
        self.waited = 0  # steps waited in a row in front of a shut door
        self.spins = 0  # escape turns since the robot last drove three steps in a row
        self.forward_run = 0
        self._doors = None  # this plan's door cells on the planning grid
        self.sealed_until = 0  # the step until which the door leaves are grown (``leaf_extent``)

    def act(self, obs, belief: Belief) -> int:
        a = self._act(obs, belief)
        if a != Action.FORWARD:
            self.forward_run = 0
        return a

    def _act(self, obs, belief: Belief) -> int:
        c, pose = self.cfg, belief.pose
        if self.t < self.sealed_until and belief.passable is not None and belief.passable.any():
            belief = self._with_leaves_grown(belief)
        fire = self._hottest(belief)
        if fire is not None:
            near = self._near_surface(belief, fire) if c.spray_distance == "surface" else fire
            d = math.hypot(near[0] - pose.x, near[1] - pose.y)
            bearing = wrap_angle(math.atan2(fire[1] - pose.y, fire[0] - pose.x) - pose.yaw)
            if d <= c.spray_reach + LAST_STRETCH and c.fire_sight and not self._fire_in_sight(belief, fire):
                d = math.inf  # across a wall: no spraying, no straight last stretch; the plan leads round
            if d <= c.spray_reach:
                if abs(bearing) <= c.spray_cone:
                    if not self._sprayed_enough(fire):
                        return int(Action.SPRAY)
                    return self._act(obs, belief)  # that fire is out: on to the next goal
                return int(Action.TURN_LEFT if bearing > 0 else Action.TURN_RIGHT)
        self.t += 1
        self._track_stuck(pose)
        if self.stuck >= 3:  # pushing against something the map has not caught: turn away
            self.stuck = 0 if self.stuck <= 4 else self.stuck - 2
            self.path, self._moving = [], False
            return int(Action.TURN_LEFT)
        goal_moved = fire is not None and (self.goal is None or math.dist(fire, self.goal) > 0.3)
        if fire is None and self.goal_is_fire:
            goal_moved = True  # the fire faded from the belief: explore again
        self.age += 1
        if not self.path or goal_moved or self.age >= c.replan_every or self._blocked(belief):
            self._plan(belief, fire)
        self._front_ahead = self.FRONT_AHEAD
        if fire is not None and d <= c.spray_reach + LAST_STRETCH:
            self.path = [fire]  # the last stretch: straight at it
            if c.spray_distance == "surface":  # up to the fire's base, into spraying reach
                self._front_ahead = FIRE_AHEAD
        leaf = self._shut_door_ahead(belief)
        if leaf is not None:  # wait out of the leaf's swing (a hinge door cannot open onto it)
            if self._retreat_from(belief, leaf):
                a = self._follow(pose, belief)
                if self.path:  # else it stood there already: wait, not turn in place
                    return a
            return self._wait_at_door(belief, leaf)
        return self._follow(pose, belief)

    # ------------------------------------------------------------------ pieces
    def _hottest(self, b: Belief):
        heat = b.heat
        if self.put_out:  # heat left where a fire was put out is not a fire
            heat = heat.copy()
            r = max(1, round(self.cfg.spray_forget / b.spec.resolution))
            for rc in b.spec.world_to_cell(np.array(self.put_out))[0]:
                cv2.circle(heat, (int(rc[1]), int(rc[0])), r, 0, -1)
        idx = int(np.argmax(heat))
        if heat.flat[idx] < self.cfg.heat_threshold:
            return None
        rc = np.array(np.unravel_index(idx, heat.shape))
        if self.cfg.fire_choice == "nearest":
            rc = self._nearest_fire(b, heat)
        return tuple(b.spec.cell_to_world(rc))

    def _near_window(self, b: Belief, rc) -> tuple[slice, slice]:
        """The window of cells within ``NEAR_SURFACE_RADIUS`` of cell ``rc`` (one fire's blob)."""
        r = int(math.ceil(NEAR_SURFACE_RADIUS / b.spec.resolution))
        return slice(max(rc[0] - r, 0), rc[0] + r + 1), slice(max(rc[1] - r, 0), rc[1] + r + 1)

    def _nearest_hot(self, b: Belief, heat: np.ndarray, window=(slice(None), slice(None))):
        """(row, col) of the hot cell (over ``heat_threshold``) of ``heat[window]`` nearest the
        robot, or None if none is."""
        rr, cc = np.nonzero(heat[window] >= self.cfg.heat_threshold)
        if not len(rr):
            return None
        rc = np.stack([rr + (window[0].start or 0), cc + (window[1].start or 0)], axis=1)
        xy = b.spec.cell_to_world(rc)
        return rc[int(np.argmin(np.hypot(xy[:, 0] - b.pose.x, xy[:, 1] - b.pose.y)))]

    def _nearest_fire(self, b: Belief, heat: np.ndarray) -> np.ndarray:
        """(row, col) of the hottest cell within ``NEAR_SURFACE_RADIUS`` of the hot cell nearest the
        robot: the nearest fire's peak (hot cells of equal heat elsewhere do not take turns)."""
        rows, cols = self._near_window(b, self._nearest_hot(b, heat))
        win = heat[rows, cols]
        j = np.unravel_index(int(np.argmax(win)), win.shape)
        return np.array([j[0] + rows.start, j[1] + cols.start])

    def _near_surface(self, b: Belief, fire: tuple[float, float]) -> tuple[float, float]:
        """The hot cell (over ``heat_threshold``) of ``fire``'s blob nearest the robot: the fire's
        near surface, which a fire's solid base keeps the robot's centre from ever being as close
        to as to the hottest cell (its middle, for a fire seen all round)."""
        (fr, fc), _ = b.spec.world_to_cell(np.array(fire))
        rc = self._nearest_hot(b, b.heat, self._near_window(b, (fr, fc)))
        if rc is None:
            return fire
        x, y = b.spec.cell_to_world(rc)
        return float(x), float(y)

    def _fire_in_sight(self, b: Belief, fire: tuple[float, float]) -> bool:
        """Whether the straight line from the robot to ``fire`` crosses no occupied cell of the
        belief (``occupied_u8``) but the fire's base (``FIRE_BASE``): spraying, or the last stretch
        straight at it, needs that line."""
        pose = [(b.pose.x, b.pose.y)]
        return bool(clear_lines(b.occupancy, b.spec, pose, fire, FIRE_BASE, at=self.cfg.occupied_u8)[0])

    def _sprayed_enough(self, fire: tuple[float, float]) -> bool:
        """Count a SPRAY at ``fire``; True (and ``fire`` taken for out) once it had its patience."""
        if self.spray_target is None or math.dist(fire, self.spray_target) > 0.3:
            self.spray_target, self.spray_steps = fire, 0
        self.spray_steps += 1
        if not self.cfg.spray_patience or self.spray_steps <= self.cfg.spray_patience:
            return False
        self.put_out.append(self.spray_target)
        self.spray_target, self.spray_steps = None, 0
        return True

    def _track_stuck(self, pose) -> None:
        if (
            self.last_pose is not None
            and math.hypot(pose.x - self.last_pose.x, pose.y - self.last_pose.y) < 0.02
            and self._moving
        ):
            self.stuck = min(self.stuck + 2, 6)
            # remember where it pushed (a corner, a low edge the LiDAR misses) as an obstacle
            ahead = self.cfg.inflate + 0.1
            self.bumps.append((pose.x + ahead * math.cos(pose.yaw), pose.y + ahead * math.sin(pose.yaw),
                               self.t + self.cfg.bump_memory))  # fmt: skip
        else:
            self.stuck = max(0, self.stuck - 1)
        self.last_pose = pose

    _moving = False

    def _block(self, b: Belief) -> int:
        """k: the coarse planning grid's cells are k x k blocks of ``b.spec``'s."""
        return max(1, int(round(self.cfg.plan_cell / b.spec.resolution)))

    def planning_grid(self, b: Belief, doors: bool = False) -> tuple[np.ndarray, np.ndarray, GridSpec]:
        """(blocked, unknown) bool masks on the coarse planning grid, and its GridSpec; with
        ``doors``, the door leaves the camera saw are not blocked (``_door_cells``, ``_soft``)."""
        g = self._grids(b, doors)
        self._doors, self._soft = g.door, g.soft
        return g.blocked, g.unknown, g.spec

    def _grids(self, b: Belief, doors: bool) -> _Grids:
        """``planning_grid``'s masks, the door cells and their soft ring, and the obstacles before
        inflation, without touching the plan's state (expired bumps are dropped)."""
        c, s = self.cfg, b.spec
        k = self._block(b)
        spec = s.coarsened(k)
        blocked, unknown = block_occupancy(b.occupancy, k, c.free_u8, c.occupied_u8)
        self.bumps = [bp for bp in self.bumps if bp[2] > self.t]
        if self.bumps:
            rc, inside = spec.world_to_cell(np.array([bp[:2] for bp in self.bumps]))
            blocked[rc[inside, 0], rc[inside, 1]] = True
        door = self._door_cells(b, blocked) if doors else np.zeros_like(blocked)
        blocked &= ~door
        r = int(math.ceil(c.inflate / spec.resolution))
        disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
        inflated = cv2.dilate(blocked.astype(np.uint8), disk).astype(bool)
        # a door's leaf and its inflation are passable at a cost, so a path keeps off a leaf
        # that stands open where there is room (and goes through a shut one where there is none)
        soft = None
        if door.any():
            soft = cv2.dilate(door.astype(np.uint8), disk).astype(bool) & ~inflated
        # the robot may stand inside the inflation (closer to a wall than its radius says, from map
        # noise, or in a doorway beside its jamb): free its own cell and the raw-free ring around
        # it, ``exit_ring`` cells wide, so a path out exists
        (sr, sc), _ = spec.world_to_cell(np.array([b.pose.x, b.pose.y]))
        n = r if c.exit_ring else 1
        r0, r1, c0, c1 = max(sr - n, 0), sr + n + 1, max(sc - n, 0), sc + n + 1
        inflated[r0:r1, c0:c1] = blocked[r0:r1, c0:c1]
        return _Grids(inflated, unknown, spec, door, soft, blocked)

    def _door_cells(self, b: Belief, blocked: np.ndarray) -> np.ndarray:
        """Planning cells blocked now where the camera saw a door leaf, less the doors given up
        on (all False with ``doors`` off or no door mask in the belief)."""
        if self.cfg.doors == "off" or b.passable is None:
            return np.zeros_like(blocked)
        return blocked & block_any(b.passable & (self._held(b) <= self.t), self._block(b))

    def _held(self, b: Belief) -> np.ndarray:
        """``held_until`` over ``b.spec`` (made, or made again for a new grid, with nothing held)."""
        if self.held_until is None or self.held_until.shape != b.passable.shape:
            self.held_until = np.zeros(b.passable.shape, np.int64)
        return self.held_until

    def _plan(self, b: Belief, fire) -> None:
        """Plan on the LiDAR map; where that finds no way (to the fire, or to any frontier: the
        doors were shut when the LiDAR looked) and ``doors`` is on, plan again through the door
        leaves the camera saw, and with a fire out of reach even so, search on through them."""
        self.age = 0
        doors = self.cfg.doors != "off" and b.passable is not None and bool(b.passable.any())
        if doors and (self.cfg.doors == "always" or (fire is not None and self.cfg.fire_doors)):
            self._plan_on(b, fire, doors=True)
        else:
            self._plan_on(b, fire, doors=False)
            if self.path or not doors:
                return
            self._plan_on(b, fire, doors=True)
        if not self.path and fire is not None:
            self._plan_on(b, None, doors=True)
        if not self.path and self._release_held(b):  # no other way: wait at the held doors again
            self._plan(b, fire)
        if not self.path and doors and self.cfg.leaf_extent > 0 and self.sealed_until < self.t:
            # no way out at all: the leaves seen in part are doors along their whole width a while
            self.sealed_until = self.t + SEALED_STEPS
            self._plan(self._with_leaves_grown(b), fire)

    def _with_leaves_grown(self, b: Belief) -> Belief:
        """``b`` with its door cells grown along the leaves' LiDAR line (``door_leaves``)."""
        return dataclasses.replace(b, passable=door_leaves(b, self.cfg.occupied_u8, self.cfg.leaf_extent))

    def _release_held(self, b: Belief) -> bool:
        """Drop every door hold (``door_retry``); True if one was held. A held door is worth
        giving up on only while the plan has somewhere else to go: shut in a room whose door
        closed behind it, the robot waits at that door rather than turning in place."""
        if self.held_until is None or not (self._held(b) > self.t).any():
            return False
        self.held_until[:] = 0
        return True

    def _plan_on(self, b: Belief, fire, doors: bool) -> None:
        g = self._grids(b, doors)
        blocked, unknown, spec, door = g.blocked, g.unknown, g.spec, g.door
        self._doors, self._soft = door, g.soft
        (sr, sc), inside = spec.world_to_cell(np.array([b.pose.x, b.pose.y]))
        blocked[sr, sc] = False  # the robot's own cell is free, whatever the inflation says
        cost = None
        if g.soft is not None or self.cfg.clearance > self.cfg.inflate:
            cost = np.where(unknown, self.cfg.unknown_cost, 1.0)
        if g.soft is not None:
            cost[g.soft] = self.cfg.transient_cost
        if self.cfg.clearance > self.cfg.inflate:
            cost += self._clearance_cost(g.raw, spec)
        if fire is not None:
            goal = np.zeros_like(blocked)
            (gr, gc), _ = spec.world_to_cell(np.array(fire))
            yy, xx = np.ogrid[: goal.shape[0], : goal.shape[1]]
            reach = (self.cfg.spray_reach + 0.5) / spec.resolution  # the last stretch is direct
            goal = ((yy - gr) ** 2 + (xx - gc) ** 2 <= reach**2) & ~blocked
            if self.cfg.fire_sight:  # from where a straight line reaches it, not across a wall
                cells = np.argwhere(goal)
                seen = clear_lines(b.occupancy, b.spec, spec.cell_to_world(cells), fire, FIRE_BASE,
                                   at=self.cfg.occupied_u8)  # fmt: skip
                goal[cells[~seen, 0], cells[~seen, 1]] = False
            target = (gr, gc)
        else:
            known_free = ~blocked & ~unknown & ~door
            unexplored = unknown
            if self.cfg.frontier_seen and b.seen is not None:  # not a moving thing's wake
                unexplored = unknown & block_all(~b.seen, self._block(b))
            near_unknown = cv2.dilate(unexplored.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
            frontier = known_free & near_unknown
            frontier[max(sr - 2, 0) : sr + 3, max(sc - 2, 0) : sc + 3] = (
                False  # not where it stands
            )
            frontier |= self._unsearched(b, known_free, spec, (sr, sc))
            frontier |= self._doors_to_unknown(door, near_unknown)
            goal, target = frontier, None
            kept = self._committed_goal(b, frontier, spec)
            if kept is not None:  # the same frontier as before, while it still is one
                goal = np.zeros_like(frontier)
                goal[kept] = True
                target = kept
        cells = astar(blocked, unknown, (int(sr), int(sc)), goal, target, self.cfg.unknown_cost, cost)
        self.goal = (
            fire
            if fire is not None
            else (tuple(spec.cell_to_world(np.array(cells[-1]))) if cells else None)
        )
        self.goal_is_fire = fire is not None
        self.path = [tuple(spec.cell_to_world(np.array(rc))) for rc in cells[1:]]
        self._sight_grid = (blocked, spec)  # what the path was planned around, for ``_in_sight``

    def _clearance_cost(self, raw: np.ndarray, spec: GridSpec) -> np.ndarray:
        """Extra cost per planning cell near obstacles (``clearance``): ``clearance_cost`` at
        ``inflate`` from the nearest cell of ``raw`` (blocked, before inflation), falling linearly
        to 0 at ``clearance``."""
        c = self.cfg
        free = (~raw).astype(np.uint8)
        d = cv2.distanceTransform(free, cv2.DIST_L2, 3) * spec.resolution
        return c.clearance_cost * np.clip((c.clearance - d) / (c.clearance - c.inflate), 0.0, 1.0)

    @staticmethod
    def _doors_to_unknown(door: np.ndarray, near_unknown: np.ndarray) -> np.ndarray:
        """The door cells of every door (8-connected group of them) with unknown space beside it:
        a shut door with the room behind it never seen is where to search next."""
        if not (door & near_unknown).any():
            return np.zeros_like(door)
        _, labels = cv2.connectedComponents(door.astype(np.uint8), connectivity=8)
        open_to = np.unique(labels[door & near_unknown])
        return np.isin(labels, open_to[open_to > 0])

    def _unsearched(self, b: Belief, known_free: np.ndarray, spec: GridSpec, robot) -> np.ndarray:
        """Known-free planning cells the camera has not looked at, specks and the robot's own
        surroundings left out (all False when the belief does not track searching)."""
        c = self.cfg
        if not c.search_unsearched or b.searched is None:
            return np.zeros_like(known_free)
        fresh = ~block_any(b.searched, self._block(b)) & known_free
        r = max(1, int(round(c.search_min / spec.resolution / 2)))
        disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
        fresh = cv2.morphologyEx(fresh.astype(np.uint8), cv2.MORPH_OPEN, disk).astype(bool)
        # not the floor round the robot: a disk cleared in its own window, not a grid-wide mask
        n, (h, w) = int(c.search_skip / spec.resolution), fresh.shape
        r0, r1 = max(robot[0] - n, 0), min(robot[0] + n + 1, h)
        c0, c1 = max(robot[1] - n, 0), min(robot[1] + n + 1, w)
        yy, xx = np.ogrid[r0:r1, c0:c1]
        fresh[r0:r1, c0:c1] &= (yy - robot[0]) ** 2 + (xx - robot[1]) ** 2 > (
            c.search_skip / spec.resolution
        ) ** 2
        return fresh

    def _committed_goal(self, b: Belief, frontier: np.ndarray, spec: GridSpec):
        """The cell of the current exploration goal, if it should be kept (else None)."""
        if not self.cfg.commit or self.goal is None or self.goal_is_fire:
            return None
        if math.hypot(self.goal[0] - b.pose.x, self.goal[1] - b.pose.y) < self.cfg.goal_reached:
            return None
        (gr, gc), inside = spec.world_to_cell(np.array(self.goal))
        if not inside:
            return None
        r0, c0 = max(gr - 2, 0), max(gc - 2, 0)
        near = frontier[r0 : gr + 3, c0 : gc + 3]
        if not near.any():  # its unknown neighbours got mapped: pick the next frontier
            return None
        rr, cc = np.nonzero(near)
        k = int(np.argmin((rr + r0 - gr) ** 2 + (cc + c0 - gc) ** 2))
        return int(rr[k] + r0), int(cc[k] + c0)

    def _blocked(self, b: Belief) -> bool:
        if not self.path:
            return False
        pts = np.array(self.path[:4])
        rc, inside = b.spec.world_to_cell(pts)
        rc = rc[inside]
        hit = b.occupancy[rc[:, 0], rc[:, 1]] >= self.cfg.occupied_u8
        if self._doors is not None and self._doors.any():  # a shut door it plans through
            hit &= ~b.passable[rc[:, 0], rc[:, 1]]
        return bool(hit.any())

    def _follow(self, pose, belief: Belief) -> int:
        c = self.cfg
        while self.path and math.hypot(self.path[0][0] - pose.x, self.path[0][1] - pose.y) < 0.25:
            self.path.pop(0)
        if not self.path:
            self._moving = False
            return int(Action.TURN_LEFT)  # nothing to go to: look around
        target = self._in_sight(pose) if c.sight > 0 else None
        if target is None:
            target = self.path[-1]
            for p in self.path:
                if math.hypot(p[0] - pose.x, p[1] - pose.y) >= c.lookahead:
                    target = p
                    break
        bearing = wrap_angle(math.atan2(target[1] - pose.y, target[0] - pose.x) - pose.yaw)
        if self.escape and not self._front_blocked(belief):
            # front clear: one step forward before aiming again
            self.escape, self.escape_steps = 0, 0
            self._moving = True
            return int(Action.FORWARD)
        if abs(bearing) > c.aim_tol and not self.escape:
            if not (c.clear_heading and self._drive_on(belief, bearing)):
                self._moving = False
                return int(Action.TURN_LEFT if bearing > 0 else Action.TURN_RIGHT)
        elif self._front_blocked(belief):  # safety: never drive into what the LiDAR shows ahead
            if self._door_ahead(belief):
                return self._wait_at_door(belief)
            # turn one way until the front is clear (alternating sides livelocks at a wall's end)
            self._moving = False
            self.path = []
            self.spins += 1
            if self.spins > SWING_SPINS and self._hold_leaf_ahead(belief):
                self.spins = 0  # in a door's swing: that leaf is wall a while, the plan leads out
            if not self.escape:
                self.escape = self._escape_side(belief, bearing) if c.clear_heading else (1 if bearing >= 0 else -1)
            self.escape_steps += 1
            if self.escape_steps > 12:  # half a turn without a way out: try the other side
                self.escape, self.escape_steps = -self.escape, 0
            return int(Action.TURN_LEFT if self.escape > 0 else Action.TURN_RIGHT)
        self.escape, self.escape_steps = 0, 0
        self._moving = True
        self.waited = 0
        self.forward_run += 1
        if self.forward_run >= 3:
            self.spins = 0
        return int(Action.FORWARD)

    def _drive_on(self, b: Belief, bearing: float) -> bool:
        """Forward rather than turn toward ``bearing`` (the target's, beyond ``aim_tol``): it is
        within ``CLEAR_AHEAD_BEARING``, the front is clear and one turn toward it is not."""
        if abs(bearing) > CLEAR_AHEAD_BEARING or self._front_blocked(b):
            return False
        return self._front_blocked(b, b.pose.yaw + math.copysign(TURN_STEP, bearing))

    def _escape_side(self, b: Belief, bearing: float) -> int:
        """+1 (left) or -1 (right): the side of the clear heading nearest the target's bearing
        among ``ESCAPE_SCAN`` turns each way, the fewer turns on a tie; toward the target's side
        when no heading is clear."""
        best = None
        for k in range(1, ESCAPE_SCAN + 1):
            for side in (1, -1):
                turn = side * k * TURN_STEP
                if not self._front_blocked(b, b.pose.yaw + turn):
                    key = (abs(wrap_angle(bearing - turn)), k)
                    if best is None or key < best[0]:
                        best = (key, side)
        if best is None:
            return 1 if bearing >= 0 else -1
        return best[1]

    def _door_ahead(self, b: Belief) -> bool:
        """The front is blocked by door leaf cells the path goes through, and by nothing else."""
        if self._doors is None or not self._doors.any() or not self.path or self.bumps_ahead(b):
            return False
        occupied = self._occupied_ahead(b)
        if not b.passable[occupied[:, 0], occupied[:, 1]].all():
            return False
        _, spec = self._sight_grid
        rc, inside = spec.world_to_cell(np.array(self.path[:8]))
        return bool(self._doors[rc[inside, 0], rc[inside, 1]].any())

    def _shut_door_ahead(self, b: Belief) -> np.ndarray | None:
        """(k, 2) belief cells of the shut door leaf the path reaches within ``DOOR_STANDOFF`` of
        path length (occupied cells of the door mask within 0.3 m of that path point), else None."""
        if self._doors is None or not self._doors.any() or not self.path:
            return None
        pts = np.array(self.path)
        along = along_path(b.pose.x, b.pose.y, pts)
        pts = pts[along <= DOOR_STANDOFF]
        if not len(pts):
            return None
        rc, inside = b.spec.world_to_cell(pts)
        rc = rc[inside]
        shut = b.passable[rc[:, 0], rc[:, 1]] & (b.occupancy[rc[:, 0], rc[:, 1]] >= self.cfg.occupied_u8)
        if not shut.any():
            return None
        x, y = pts[inside][int(np.argmax(shut))]
        n = int(round(0.3 / b.spec.resolution))
        (r, c), _ = b.spec.world_to_cell(np.array([x, y]))
        r0, c0 = max(r - n, 0), max(c - n, 0)
        win = b.passable[r0 : r + n + 1, c0 : c + n + 1] & (
            b.occupancy[r0 : r + n + 1, c0 : c + n + 1] >= self.cfg.occupied_u8
        )
        return np.argwhere(win) + (r0, c0)

    def _retreat_from(self, b: Belief, leaf: np.ndarray) -> bool:
        """Standing within ``SWING_CLEAR`` of the shut leaf ``leaf`` (its belief cells), set the
        path to the nearest known-free planning cell ``RETREAT_TO`` from it and return
        True; else (or with no such cell reachable) False. A hinge leaf does not swing onto the
        robot: in a room whose door shut behind it, the robot waiting beside the door keeps it
        shut."""
        xy = b.spec.cell_to_world(leaf)
        if np.hypot(xy[:, 0] - b.pose.x, xy[:, 1] - b.pose.y).min() >= SWING_CLEAR:
            return False
        g = self._grids(b, doors=False)  # the plan's door cells stay as they are
        blocked, unknown, spec = g.blocked, g.unknown, g.spec
        (sr, sc), _ = spec.world_to_cell(np.array([b.pose.x, b.pose.y]))
        blocked[sr, sc] = False
        near = np.ones(blocked.shape, np.uint8)
        lrc, inside = spec.world_to_cell(xy)
        near[lrc[inside, 0], lrc[inside, 1]] = 0
        d = cv2.distanceTransform(near, cv2.DIST_L2, 3) * spec.resolution
        goal = ~blocked & ~unknown & (d >= RETREAT_TO)
        cells = astar(blocked, unknown, (int(sr), int(sc)), goal, None, self.cfg.unknown_cost)
        if not cells:
            return False
        self.path = [tuple(spec.cell_to_world(np.array(rc))) for rc in cells[1:]]
        self._sight_grid = (blocked, spec)
        self.age = self.cfg.replan_every  # plan toward the door again from there
        return bool(self.path)

    def _hold_leaf_ahead(self, b: Belief) -> bool:
        """Hold the door-leaf cells in the swept path ahead as wall (``doors`` on and some there)."""
        if self.cfg.doors == "off" or b.passable is None:
            return False
        leaf = self._occupied_ahead(b)
        leaf = leaf[b.passable[leaf[:, 0], leaf[:, 1]]]
        if not len(leaf):
            return False
        self._hold(b, leaf)
        return True

    def _occupied_ahead(self, b: Belief, yaw: float | None = None) -> np.ndarray:
        """(k, 2) the occupied cells among ``_front_cells``."""
        cells = self._front_cells(b, yaw)
        return cells[b.occupancy[cells[:, 0], cells[:, 1]] >= self.cfg.occupied_u8]

    def _hold(self, b: Belief, leaf: np.ndarray) -> None:
        """The door cells ``leaf`` (k, 2), grown by ``DOOR_HOLD_GROW``, count as wall for
        ``door_retry`` steps."""
        hold = np.zeros(b.passable.shape, np.uint8)
        hold[leaf[:, 0], leaf[:, 1]] = 1
        r = max(1, int(round(DOOR_HOLD_GROW / b.spec.resolution)))
        hold = cv2.dilate(hold, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1)))
        self._held(b)[hold > 0] = self.t + self.cfg.door_retry

    def _wait_at_door(self, b: Belief, leaf: np.ndarray | None = None) -> int:
        """IDLE in front of a shut door (``leaf``: its cells, else the occupied ones ahead) for
        ``door_wait`` steps; then the leaf counts as wall for ``door_retry`` steps and the plan goes
        elsewhere (a leaf standing open, or a door that stays shut)."""
        self._moving = False
        self.escape, self.escape_steps = 0, 0
        if leaf is None:
            leaf = self._occupied_ahead(b)
        self.waited += 1
        if self.waited > self.cfg.door_wait:
            self._hold(b, leaf)
            self.waited, self.path = 0, []
            return int(Action.TURN_LEFT)
        return int(Action.IDLE)

    def _in_sight(self, pose):
        """The farthest point of the path, within ``sight`` metres along it, that a straight line
        from the robot reaches without crossing a blocked (inflated) planning cell; None if none."""
        if self._sight_grid is None:
            return None
        blocked, spec = self._sight_grid
        pts = np.array(self.path)
        along = along_path(pose.x, pose.y, pts)
        pts = pts[along <= max(self.cfg.sight, along[0])]
        n = max(2, int(math.ceil(self.cfg.sight / (spec.resolution / 2))))
        u = np.linspace(0.0, 1.0, n)[None, :, None]
        start = np.array([pose.x, pose.y])
        samples = start + u * (pts[:, None, :] - start)  # [points, n, 2] along each sight line
        rc, inside = spec.world_to_cell(samples.reshape(-1, 2))
        hit = np.ones(len(rc), dtype=bool)  # off the grid counts as blocked
        hit[inside] = blocked[rc[inside, 0], rc[inside, 1]]
        (sr, sc), _ = spec.world_to_cell(start)
        hit &= (rc[:, 0] != sr) | (rc[:, 1] != sc)  # the robot's own cell never blocks its view
        clear = np.flatnonzero(~hit.reshape(len(pts), n).any(axis=1))
        return tuple(pts[clear[-1]]) if len(clear) else None

    FRONT_AHEAD, FRONT_HALF_WIDTH = 0.45, 0.27  # [m] the swept path ``_front_blocked`` checks
    _front_ahead = FRONT_AHEAD  # this step's length of it

    def _front_cells(self, b: Belief, yaw: float | None = None) -> np.ndarray:
        """(k, 2) rows and columns of ``b.spec`` cells in the robot's swept path over the next
        ``FRONT_AHEAD`` metres (from its front edge; ``FIRE_AHEAD`` on the last stretch to a fire),
        facing ``yaw`` (the robot's heading when None)."""
        p = b.pose
        yaw = p.yaw if yaw is None else yaw
        xs, ys = _swept_path(self._front_ahead, self.FRONT_HALF_WIDTH, b.spec.resolution / 2)
        c, s = math.cos(yaw), math.sin(yaw)
        pts = np.stack([p.x + c * xs - s * ys, p.y + s * xs + c * ys], axis=-1).reshape(-1, 2)
        rc, inside = b.spec.world_to_cell(pts)
        return rc[inside]

    def bumps_ahead(self, b: Belief, yaw: float | None = None) -> bool:
        """A felt obstacle (``bumps``) lies in the robot's swept path ahead (facing ``yaw``)."""
        p = b.pose
        yaw = p.yaw if yaw is None else yaw
        c, s = math.cos(yaw), math.sin(yaw)
        for bx, by, _ in self.bumps:
            dx, dy = bx - p.x, by - p.y
            fwd, lat = c * dx + s * dy, -s * dx + c * dy
            if 0.0 < fwd < ROBOT_FRONT + self._front_ahead and abs(lat) < self.FRONT_HALF_WIDTH:
                return True
        return False

    def _front_blocked(self, b: Belief, yaw: float | None = None) -> bool:
        """True if an occupied cell, a felt obstacle or (``scan_front``) a return of the latest scan
        lies in the robot's swept path ahead (facing ``yaw``: the robot's heading when None)."""
        return bool(len(self._occupied_ahead(b, yaw))) or self.bumps_ahead(b, yaw) or self.scan_ahead(b, yaw)

    def scan_ahead(self, b: Belief, yaw: float | None = None) -> bool:
        """A return of the latest scan (``Belief.scan``, robot frame) lies in the swept path ahead
        when facing ``yaw`` (False without ``scan_front`` or a scan)."""
        if not self.cfg.scan_front or b.scan is None or not len(b.scan):
            return False
        turn = 0.0 if yaw is None else yaw - b.pose.yaw
        c, s = math.cos(turn), math.sin(turn)
        fwd = c * b.scan[:, 0] + s * b.scan[:, 1]  # the returns in the turned robot's frame
        lat = -s * b.scan[:, 0] + c * b.scan[:, 1]
        ahead = (fwd > ROBOT_FRONT) & (fwd < ROBOT_FRONT + self._front_ahead) & (np.abs(lat) < self.FRONT_HALF_WIDTH)
        return bool(ahead.any())


def door_leaves(b: Belief, occupied_u8: int, extent: float) -> np.ndarray:
    """(H, W) bool over ``b.spec``: the camera's door cells (``b.passable``, some) and the occupied
    cells of the belief within ``extent`` [m] of them along occupied cells (an 8-connected
    geodesic dilation, one cell per step, in the door cells' bounding box grown by ``extent``): a
    shut leaf the camera saw in part, along its whole width in the LiDAR's line."""
    n = int(round(extent / b.spec.resolution))
    rows, cols = np.nonzero(b.passable)
    h, w = b.passable.shape
    r0, r1 = max(rows.min() - n, 0), min(rows.max() + n + 1, h)
    c0, c1 = max(cols.min() - n, 0), min(cols.max() + n + 1, w)
    seen = b.passable[r0:r1, c0:c1]
    occupied = ((b.occupancy[r0:r1, c0:c1] >= occupied_u8) | seen).astype(np.uint8)
    grown, kernel = seen.astype(np.uint8), np.ones((3, 3), np.uint8)
    for _ in range(n):
        nxt = cv2.dilate(grown, kernel) & occupied
        if np.array_equal(nxt, grown):
            break
        grown = nxt
    out = b.passable.copy()
    out[r0:r1, c0:c1] |= grown.astype(bool)
    return out


@functools.lru_cache(maxsize=8)
def _swept_path(ahead: float, half_width: float, step: float) -> tuple[np.ndarray, np.ndarray]:
    """(xs, ys) [m] sample points of the swept path in the robot's frame: from its front edge
    (``ROBOT_FRONT``) ``ahead`` metres on, ``half_width`` each side, ``step`` apart (read-only: shared by
    every heading ``_front_cells`` checks)."""
    xs, ys = np.meshgrid(np.arange(ROBOT_FRONT, ROBOT_FRONT + ahead, step),
                         np.arange(-half_width, half_width + 1e-9, step))  # fmt: skip
    xs.flags.writeable = ys.flags.writeable = False
    return xs, ys
