"""The heuristic searcher: find the fire with camera viewpoints, reach it, keep it in the spray.

On the robot's belief (occupancy and heat grids, searched floor, estimated pose: what the DQN sees,
before cropping), each step:

1. **Fires.** Heat-grid blobs over ``heat_threshold`` (blobs closer than two cells merged) are fires;
   the target is the nearest, kept while it stays in the belief. Heat where a fire was taken for out
   (``spray_patience``) is no fire.
2. **Spray.** With the target's nearest hot cell within ``spray_reach`` of the robot: spray while its
   centre lies within ``spray_aim`` of the heading (the 30 deg cone keeps it under water), else turn
   toward it. A fire put out fades from the heat grid within a few frames, and the target with it.
3. **Approach.** Otherwise drive to the cells from which it is in reach.
4. **Search.** With no fire: the camera viewpoint (``fireugv.agent.viewpoints``) that reveals the most
   unsearched floor per second of driving and turning, committed to until it is reached and faced,
   until its score falls under ``view_keep`` of the best, or until it makes no progress for
   ``goal_timeout`` steps (then it is blacklisted for ``blacklist_steps``).
5. **Plan.** One Dijkstra from the robot over the planning grid (``agent.astar.distance_field``):
   occupied cells inflated by the robot radius are blocked, unknown cells cost ``unknown_cost``,
   and cells seen free before and blocked now (a door that closed, a cart; ``Belief.passable`` adds
   those the labelled oracle knows of) cost ``transient_cost``: a plan may go through them.
6. **Drive.** Turn toward the farthest path point within ``sight`` that a straight line reaches, or
   drive forward when facing it. Never into what the LiDAR shows ahead: in front of a transient
   blockage, wait ``door_wait`` steps for it to clear, then hold it closed for ``door_retry`` steps
   and plan elsewhere; in front of anything else, turn away. After pushing without moving, turn away
   and remember the spot as an obstacle for ``bump_memory`` steps.

``make_heuristic(cfg)`` builds the variant ``cfg.search`` names: this searcher (``viewpoint``) or the
paper's baseline (``frontier``: ``agent.frontier_baseline``).
"""

from __future__ import annotations

import dataclasses
import math

import cv2
import numpy as np

from ..config import HeuristicConfig, heuristic_preset
from ..geometry import along_path, wrap_angle
from ..grid import GridSpec, block_all, block_any, block_occupancy
from ..types import Action, Belief
from .astar import distance_field, path_to
from .frontier_baseline import FrontierBaseline
from .viewpoints import Viewpoint, best_viewpoint, clear_lines, view_gain, visible_cells

MAX_CANDIDATES = 200  # viewpoints scored per search: the nearest by path
FACE_TOL = math.radians(15)  # [rad] a viewpoint's heading is faced within this
SURE_FREE_U8, SURE_STEPS = 40, 6  # a cell seen at most this occupied this many steps was free
WINDOW_STEP = 32  # [cells] the planning window's sides are multiples of this
MARGIN = 3.0  # [m] the planning window: the known part of the map and this much around it


def preset(name: str) -> HeuristicConfig:
    """A named ``HeuristicConfig`` (``fireugv.config.HEURISTIC_PRESETS``)."""
    return heuristic_preset(name)


def make_heuristic(cfg: HeuristicConfig | None = None):
    """The heuristic policy ``cfg.search`` names (``viewpoint`` or ``frontier``)."""
    cfg = cfg or HeuristicConfig()
    if cfg.search == "viewpoint":
        return HeuristicPolicy(cfg)
    if cfg.search == "frontier":
        return FrontierBaseline(cfg)
    raise ValueError(f"heuristic.search: {cfg.search!r} is not one of viewpoint, frontier")


def parse_fields(text: str) -> dict:
    """``"sight=0,commit=false"`` -> ``{"sight": 0.0, "commit": False}`` for ``HeuristicConfig``;
    a ValueError names the fields when an item is not FIELD=VALUE of one."""
    fields = {f.name: f.type for f in dataclasses.fields(HeuristicConfig)}
    out: dict = {}
    for item in filter(None, text.split(",")):
        key, sep, value = item.partition("=")
        if not sep or key not in fields:
            raise ValueError(
                f"{item!r} is not FIELD=VALUE of HeuristicConfig ({', '.join(fields)})"
            )
        kind = fields[key]
        if kind in (bool, "bool"):
            out[key] = value.lower() in ("1", "true", "yes", "on")
        elif kind in (int, "int"):
            out[key] = int(value)
        elif kind in (str, "str"):
            out[key] = value
        else:
            out[key] = float(value)
    return out


@dataclasses.dataclass
class PlanGrid:
    """One step's planning window: the coarse grid ``spec`` cut to the known map and a margin.

    blocked : (h, w) bool, inflated obstacles the robot may not enter.
    cost : (h, w) float, per-cell move cost (``inf`` where blocked).
    unknown, transient : (h, w) bool.
    occluder : (h, w) bool, raw (not inflated) obstacles: what a camera view stops at.
    free : (h, w) bool, known-free cells (not blocked, not unknown).
    start : (row, col) of the robot.
    """

    spec: GridSpec
    blocked: np.ndarray
    cost: np.ndarray
    unknown: np.ndarray
    transient: np.ndarray
    occluder: np.ndarray
    free: np.ndarray
    start: tuple[int, int]
    window: tuple[int, int, int, int]  # (r0, r1, c0, c1) of the window on the full coarse grid
    transient_raw: np.ndarray  # (h, w) bool, the transient cells themselves (not inflated)
    dist: np.ndarray | None = None
    pred: np.ndarray | None = None

    def field(self) -> np.ndarray:
        """[m] path lengths from the robot (one Dijkstra, then cached)."""
        if self.dist is None:
            d, self.pred = distance_field(self.cost, self.start)
            self.dist = d * self.spec.resolution
        return self.dist

    def path(self, goal: tuple[int, int]) -> list[tuple[float, float]]:
        """World points from the robot's next cell to ``goal`` (a cell), [] when unreachable."""
        self.field()
        cells = path_to(self.pred, self.start, goal)
        return [tuple(self.spec.cell_to_world(np.array(rc))) for rc in cells[1:]]

    def cell(self, xy) -> tuple[tuple[int, int], bool]:
        rc, inside = self.spec.world_to_cell(np.asarray(xy, dtype=np.float64))
        return (int(rc[0]), int(rc[1])), bool(inside)


class HeuristicPolicy:
    """``act(obs, belief) -> action`` (the module docstring); the observation itself is not needed."""

    name = "astar_viewpoint"

    def __init__(self, cfg: HeuristicConfig | None = None):
        self.cfg = cfg or heuristic_preset("viewpoint")
        self.reset()

    def reset(self) -> None:
        self.t = 0
        self.path: list[tuple[float, float]] = []
        self.goal: Viewpoint | None = None
        self.fire: tuple[float, float] | None = None  # the target fire's centre
        self.spray_target: tuple[float, float] | None = None
        self.spray_steps = 0
        self.put_out: list[tuple[float, float]] = []
        self.blacklist: list[tuple[float, float, int]] = []  # (x, y, expiry step)
        self.held_until: np.ndarray | None = None  # coarse cells of a passage given up on: expiry step
        self.bumps: list[tuple[float, float, int]] = []  # felt, not mapped: (x, y, expiry)
        self.ever_free: np.ndarray | None = None  # steps each coarse cell was seen known-free
        self.waiting = 0
        self.escape = self.escape_steps = 0
        self.stuck = 0
        self.last_pose = None
        self._moving = False
        self.age = 0
        self.best_path = math.inf
        self.progress_t = 0
        self.looked: np.ndarray | None = None  # coarse cells a reached viewpoint's view covered
        self._grid: PlanGrid | None = None
        self._grid_t = -1
        self.visits: np.ndarray | None = None  # last step the robot was near, on 1 m cells

    # ------------------------------------------------------------------ the step
    def act(self, obs, belief: Belief) -> int:
        c, pose = self.cfg, belief.pose
        self.t += 1
        fires = self._fires(belief)
        # every step: the memory of free cells and the front check's grid; over the fires too
        self._plan_grid(belief, [cells for _, cells in fires])
        self._visit(belief)
        fire = self._choose_fire(fires, pose)
        if fire is not None:
            centre, near_d = fire
            bearing = wrap_angle(math.atan2(centre[1] - pose.y, centre[0] - pose.x) - pose.yaw)
            spraying = self.spray_target is not None and math.dist(centre, self.spray_target) < 0.5
            in_reach = near_d <= c.spray_reach + (0.2 if spraying else 0.0)  # hysteresis
            if in_reach and self._clear_shot(belief, np.array([[pose.x, pose.y]]), centre)[0]:
                if abs(bearing) <= c.spray_aim:
                    if not self._sprayed_enough(centre):
                        self._moving = False
                        return int(Action.SPRAY)
                    return self.act_search(belief)
                self._moving = False
                return int(Action.TURN_LEFT if bearing > 0 else Action.TURN_RIGHT)
        if fire is None or self.spray_target is None or math.dist(fire[0], self.spray_target) >= 0.5:
            self.spray_target, self.spray_steps = None, 0
        self._track_stuck(pose)
        if self.stuck >= 3:  # pushing against something the map has not caught: turn away
            self.stuck = 0 if self.stuck <= 4 else self.stuck - 2
            self.path, self._moving = [], False
            return int(Action.TURN_LEFT)
        if fire is not None:
            return self._approach(belief, fire[0])
        return self.act_search(belief)

    def act_search(self, belief: Belief) -> int:
        """The step with no fire to go to: toward the committed viewpoint, or a new one."""
        c, pose = self.cfg, belief.pose
        self.fire = None
        self.age += 1
        goal = self.goal
        if goal is not None and math.hypot(goal.x - pose.x, goal.y - pose.y) < c.goal_reached:
            err = wrap_angle(goal.heading - pose.yaw)
            if abs(err) > FACE_TOL:  # there: face the view
                self._moving = False
                return int(Action.TURN_LEFT if err > 0 else Action.TURN_RIGHT)
            self._looked(belief, goal)  # reached and faced: the camera has had its look
            self.goal = None
        if self.goal is None or self.age >= c.search_every:
            self._search(belief)
        elif self.age % c.replan_every == 0 or not self.path or self._path_blocked(belief):
            self._replan(belief)
        if self.goal is None:  # nothing left to search: look around
            self._moving = False
            return int(Action.TURN_LEFT)
        return self._follow(belief)

    # ------------------------------------------------------------------ fires
    def _fires(self, b: Belief) -> list[tuple[tuple[float, float], np.ndarray]]:
        """(centre, hot cells (n, 2) [m]) of every heat blob over the threshold, put-out ones left out."""
        hot = (b.heat >= self.cfg.heat_threshold).astype(np.uint8)
        if not hot.any():
            return []
        r = max(1, round(self.cfg.spray_forget / b.spec.resolution))
        for x, y in self.put_out:
            (row, col), inside = b.spec.world_to_cell(np.array([x, y]))
            if inside:
                cv2.circle(hot, (int(col), int(row)), r, 0, -1)
        rows, cols = np.nonzero(hot)
        if not len(rows):
            return []
        r0, r1, c0, c1 = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
        patch = hot[r0:r1, c0:c1]
        joined = cv2.dilate(patch, np.ones((3, 3), np.uint8))  # blobs a cell apart are one fire
        n, labels = cv2.connectedComponents(joined, connectivity=8)
        out = []
        heat = b.heat[r0:r1, c0:c1].astype(np.float64)
        for k in range(1, n):
            rr, cc = np.nonzero((labels == k) & (patch > 0))
            w = heat[rr, cc]
            cells = b.spec.cell_to_world(np.stack([rr + r0, cc + c0], axis=1))
            centre = (cells * w[:, None]).sum(axis=0) / w.sum()
            out.append(((float(centre[0]), float(centre[1])), cells))
        return out

    def _choose_fire(self, fires, pose) -> tuple[tuple[float, float], float] | None:
        """(centre, distance from the robot to its nearest hot cell) of the target fire: the one
        kept from before if it is still there, else the nearest."""
        if not fires:
            self.fire = None
            return None
        near = [
            float(np.min(np.hypot(cells[:, 0] - pose.x, cells[:, 1] - pose.y)))
            for _, cells in fires
        ]
        pick = int(np.argmin(near))
        if self.fire is not None:
            d = [math.dist(self.fire, f[0]) for f in fires]
            if min(d) < 0.6:
                pick = int(np.argmin(d))
        self.fire = fires[pick][0]
        self._fire_cells = fires[pick][1]
        return fires[pick][0], near[pick]

    def _sprayed_enough(self, fire: tuple[float, float]) -> bool:
        """Count a SPRAY at ``fire``; True (and ``fire`` taken for out) once it had its patience."""
        if self.spray_target is None or math.dist(fire, self.spray_target) > 0.5:
            self.spray_target, self.spray_steps = fire, 0
        self.spray_steps += 1
        if not self.cfg.spray_patience or self.spray_steps <= self.cfg.spray_patience:
            return False
        self.put_out.append(self.spray_target)
        self.spray_target, self.spray_steps, self.fire = None, 0, None
        return True

    def _approach(self, b: Belief, centre: tuple[float, float]) -> int:
        """Plan to the cells from which the target fire is in reach, and drive."""
        if self.goal is not None and self.goal.gain > 0.0:
            self.goal = None  # a search goal; a patrol goal (no way to the fire yet) is kept
        self.age += 1
        if not self.path or self.age >= self.cfg.replan_every or self._path_blocked(b):
            g = self._plan_grid(b)
            near = np.zeros(g.blocked.shape, np.uint8)
            rc, inside = g.spec.world_to_cell(self._fire_cells)
            near[rc[inside, 0], rc[inside, 1]] = 1
            reach = max(1, int((self.cfg.spray_reach - 0.1) / g.spec.resolution))
            disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * reach + 1, 2 * reach + 1))
            goal = cv2.dilate(near, disk).astype(bool) & ~g.blocked
            cells = np.argwhere(goal)
            if len(cells):  # only where the water reaches it (no other fire, no wall in between)
                shot = self._clear_shot(b, g.spec.cell_to_world(cells), centre)
                goal[cells[~shot, 0], cells[~shot, 1]] = False
            field = g.field()
            dist = np.where(goal, field, np.inf)
            k = int(np.argmin(dist))
            self.age = 0
            if not np.isfinite(dist.flat[k]):  # no way into reach known (a door shut whenever the
                # LiDAR looked, a gap in the map): go round the places it has not been lately, where
                # a door it passed shut may be seen open
                self.goal = self.goal if self.goal is not None and self.goal.gain == 0.0 else None
                if self.goal is None or math.hypot(self.goal.x - b.pose.x, self.goal.y - b.pose.y) < 0.5:
                    self.goal = self._patrol(g, field, b.pose)
                if self.goal is None:
                    self._moving = False
                    return int(Action.IDLE)
                (gr, gc), _ = g.cell((self.goal.x, self.goal.y))
                self.path = g.path((gr, gc))
                return self._follow(b)
            self.path = g.path(np.unravel_index(k, dist.shape))
        p = b.pose
        if math.hypot(centre[0] - p.x, centre[1] - p.y) <= self.cfg.spray_reach + 0.8 and self._clear_shot(
            b, np.array([[p.x, p.y]]), centre
        )[0]:
            self.path = [centre]  # the last stretch: straight at it
        return self._follow(b)

    def _clear_shot(self, b: Belief, points: np.ndarray, centre) -> np.ndarray:
        """(n,) bool: whether the straight line from each of ``points`` (n, 2) [m] to the target
        fire's ``centre`` crosses no occupied cell but the fire's own (its hot cells and a cell round
        them): the spray's line of sight (a fire put out still stands in the way of one behind it)."""
        own = np.max(np.hypot(*(self._fire_cells - np.asarray(centre)).T)) + 1.5 * b.spec.resolution
        return clear_lines(b.occupancy, b.spec, points, centre, own, at=self.cfg.occupied_u8)

    # ------------------------------------------------------------------ search
    def _search(self, b: Belief) -> None:
        """Choose (or keep) the viewpoint to go to, and plan the path there."""
        c, pose = self.cfg, b.pose
        self.age = 0
        g = self._plan_grid(b)
        dist = g.field()
        target = self._targets(b, g)
        best = self._best_view(g, target, dist, pose) if target.any() else None
        if best is None:  # nothing left to see from what is known: go where it has not been lately
            best = self._patrol(g, dist, pose)
        if not self._keep_goal(g, target, dist, pose, best):
            self.goal = best
            self.best_path, self.progress_t = math.inf, self.t
        if self.goal is None:
            self.path = []
            return
        (gr, gc), _ = g.cell((self.goal.x, self.goal.y))
        path_m = dist[gr, gc]
        if path_m < self.best_path - 0.1:
            self.best_path, self.progress_t = path_m, self.t
        if self.t - self.progress_t > c.goal_timeout or not np.isfinite(path_m):
            self.blacklist.append((self.goal.x, self.goal.y, self.t + c.blacklist_steps))
            self.goal, self.path = None, []
            return
        self.path = g.path((gr, gc))

    def _replan(self, b: Belief) -> None:
        """A new path to the committed goal (blacklisted when it makes no progress)."""
        g = self._plan_grid(b)
        (gr, gc), _ = g.cell((self.goal.x, self.goal.y))
        path_m = g.field()[gr, gc]
        if path_m < self.best_path - 0.1:
            self.best_path, self.progress_t = path_m, self.t
        if self.t - self.progress_t > self.cfg.goal_timeout or not np.isfinite(path_m):
            self.blacklist.append((self.goal.x, self.goal.y, self.t + self.cfg.blacklist_steps))
            self.goal, self.path = None, []
            return
        self.path = g.path((gr, gc))

    def _targets(self, b: Belief, g: PlanGrid) -> np.ndarray:
        """(h, w) bool: known-free floor the camera has not looked at (specks left out), and
        frontier cells (known free next to unknown); not near blacklisted goals."""
        c = self.cfg
        r0, r1, c0, c1 = g.window
        k = self._block(b)
        frontier = g.free & cv2.dilate(g.unknown.view(np.uint8), np.ones((3, 3), np.uint8)).astype(
            bool
        )
        target = frontier | (g.unknown if self.cfg.view_unknown else False)
        if self.looked is not None:
            target = target & ~self.looked[r0:r1, c0:c1]
        if b.searched is not None:
            looked = block_any(b.searched, k)[r0:r1, c0:c1]
            fresh = (g.free | g.transient) & ~looked
            rad = max(1, int(round(c.search_min / g.spec.resolution / 2)))
            disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * rad + 1, 2 * rad + 1))
            fresh = cv2.morphologyEx(fresh.view(np.uint8), cv2.MORPH_OPEN, disk).astype(bool)
            if self.looked is not None:
                fresh &= ~self.looked[r0:r1, c0:c1]
            target = target | fresh
        self.blacklist = [q for q in self.blacklist if q[2] > self.t]
        if self.blacklist:
            mask = np.zeros(target.shape, np.uint8)
            rad = int(c.blacklist_radius / g.spec.resolution)
            for x, y, _ in self.blacklist:
                (row, col), inside = g.cell((x, y))
                if inside:
                    cv2.circle(mask, (col, row), rad, 1, -1)
            target &= mask == 0
        return target

    def _looked(self, b: Belief, goal: Viewpoint) -> None:
        """Remember the cells a reached viewpoint's view covered: they are no target again (what
        the heat grid still shows unsearched there, the camera could not mark from where it was)."""
        g, c = self._grid, self.cfg
        full = b.spec.coarsened(self._block(b))
        if self.looked is None or self.looked.shape != full.shape:
            self.looked = np.zeros(full.shape, bool)
        seen = visible_cells(g.occluder, g.spec, (goal.x, goal.y), goal.heading, c.view_range,
                             c.view_fov, c.view_rays)  # fmt: skip
        r0, _, c0, _ = g.window
        rows, cols = np.unravel_index(seen, g.occluder.shape)
        self.looked[rows + r0, cols + c0] = True

    def _patrol(self, g: PlanGrid, dist: np.ndarray, pose) -> Viewpoint | None:
        """With nothing left to see: the reachable place the robot has been away from longest per
        second of driving (doors it passed closed may be open now). A goal with no gain."""
        c = self.cfg
        cells = self._candidates(g, dist, within=None)[1:]
        if not len(cells):
            return None
        points = g.spec.cell_to_world(cells)
        path_m = dist[cells[:, 0], cells[:, 1]]
        vr, inside = self._visit_spec.world_to_cell(points)
        last = np.where(inside, self.visits[vr[:, 0], vr[:, 1]], -1000)
        score = np.where(path_m >= 2.0, (self.t - last) / (path_m / c.speed + c.view_time0), -np.inf)
        k = int(np.argmax(score))
        if not np.isfinite(score[k]):
            return None
        heading = math.atan2(points[k, 1] - pose.y, points[k, 0] - pose.x)
        return Viewpoint(float(points[k, 0]), float(points[k, 1]), heading, 0.0, float(score[k]))

    def _visit(self, b: Belief) -> None:
        """Stamp the step into the coarse visit grid round the robot."""
        if self.visits is None:
            self._visit_spec = b.spec.coarsened(max(1, int(round(1.0 / b.spec.resolution))))
            self.visits = np.full(self._visit_spec.shape, -1000, np.int64)
        (r, col), inside = self._visit_spec.world_to_cell(np.array([b.pose.x, b.pose.y]))
        if inside:
            self.visits[max(r - 1, 0) : r + 2, max(col - 1, 0) : col + 2] = self.t

    def _candidates(self, g: PlanGrid, dist: np.ndarray, within: np.ndarray | None = None) -> np.ndarray:
        """(k, 2) cells of candidate viewpoints: reachable known-free cells on the lattice (within
        ``view_range`` of a target cell where ``within`` is the target), the nearest
        ``MAX_CANDIDATES`` by path, and the robot's own cell first."""
        step = max(1, int(round(self.cfg.view_spacing / g.spec.resolution)))
        lattice = np.zeros(g.free.shape, bool)
        lattice[::step, ::step] = True
        ok = lattice & g.free & ~g.blocked & np.isfinite(dist)
        if within is not None:
            far = cv2.distanceTransform((~within).view(np.uint8), cv2.DIST_L2, 5)
            ok &= far * g.spec.resolution <= self.cfg.view_range
        if self.blacklist:
            rad = self.cfg.blacklist_radius
            xy = g.spec.cell_to_world(np.argwhere(ok))
            for x, y, _ in self.blacklist:
                near = np.hypot(xy[:, 0] - x, xy[:, 1] - y) < rad
                rc = np.argwhere(ok)[near]
                ok[rc[:, 0], rc[:, 1]] = False
                xy = g.spec.cell_to_world(np.argwhere(ok))
        cells = np.argwhere(ok)
        if len(cells) > MAX_CANDIDATES:
            order = np.argsort(dist[cells[:, 0], cells[:, 1]])[:MAX_CANDIDATES]
            cells = cells[order]
        return np.vstack([np.array([g.start]), cells]) if len(cells) else np.array([g.start])

    def _best_view(
        self, g: PlanGrid, target: np.ndarray, dist: np.ndarray, pose
    ) -> Viewpoint | None:
        c = self.cfg
        cells = self._candidates(g, dist, within=target)
        points = g.spec.cell_to_world(cells)
        gain = view_gain(g.occluder, self._worth(g, target), g.spec, points, c.view_range, c.view_fov,
                         c.view_rays)  # fmt: skip
        path_m = dist[cells[:, 0], cells[:, 1]]
        arrival = np.arctan2(points[:, 1] - pose.y, points[:, 0] - pose.x)
        arrival[0] = pose.yaw
        pick = best_viewpoint(
            gain, path_m, arrival, c.speed, c.turn_rate, c.view_time0, c.view_min_gain
        )
        if pick is None:
            return None
        k, j, scores = pick
        self._scores = (cells, scores)
        x, y = (pose.x, pose.y) if k == 0 else points[k]
        heading = j * 2.0 * math.pi / c.view_rays
        return Viewpoint(
            float(x), float(y), float(wrap_angle(heading)), float(gain[k, j]), float(scores[k, j])
        )

    def _worth(self, g: PlanGrid, target: np.ndarray) -> np.ndarray:
        """(h, w) float32 worth per m^2 of seeing each target cell: ``view_unknown_weight`` for
        unknown ones (they may hide more floor than they are), 1 for known floor still to search."""
        w = target.astype(np.float32)
        w[target & g.unknown] = self.cfg.view_unknown_weight
        return w

    def _keep_goal(self, g: PlanGrid, target, dist, pose, best: Viewpoint | None) -> bool:
        """Whether the committed viewpoint stays: reachable, and its score now at least
        ``view_keep`` of the best new one's (a patrol goal: while there is no view to go to)."""
        goal, c = self.goal, self.cfg
        if goal is None or not c.commit:
            return False
        (gr, gc), inside = g.cell((goal.x, goal.y))
        if not inside or not np.isfinite(dist[gr, gc]):
            return False
        if goal.gain == 0.0:
            return best is None or best.gain == 0.0
        if best is not None and best.gain == 0.0:
            best = None
        j = (
            int(round(wrap_angle(goal.heading) % (2 * math.pi) / (2 * math.pi / c.view_rays)))
            % c.view_rays
        )
        gain = view_gain(g.occluder, self._worth(g, target), g.spec, np.array([[goal.x, goal.y]]), c.view_range,
                         c.view_fov, c.view_rays)[0, j]  # fmt: skip
        if gain < c.view_min_gain:
            return False
        if best is None:
            return True
        arrival = math.atan2(goal.y - pose.y, goal.x - pose.x)
        turn = abs(wrap_angle(goal.heading - arrival))
        score = gain / (dist[gr, gc] / c.speed + turn / c.turn_rate + c.view_time0)
        return score >= c.view_keep * best.score

    # ------------------------------------------------------------------ the planning grid
    def _block(self, b: Belief) -> int:
        return max(1, int(round(self.cfg.plan_cell / b.spec.resolution)))

    def _plan_grid(self, b: Belief, include=()) -> PlanGrid:
        """This step's planning window (cached for the step), over the known map, a margin, and
        the world points (arrays (n, 2)) in ``include``."""
        if self._grid is not None and self._grid_t == self.t:
            return self._grid
        c = self.cfg
        k = self._block(b)
        full = b.spec.coarsened(k)
        blocked, unknown = block_occupancy(b.occupancy, k, c.free_u8, c.occupied_u8)
        free_now = ~blocked & ~unknown
        if self.ever_free is None or self.ever_free.shape != free_now.shape:
            self.ever_free = np.zeros(free_now.shape, np.uint8)
        # surely free (not just a ray grazing a wall seen for the first time), several steps running
        sure = block_all(b.occupancy <= SURE_FREE_U8, k)
        np.minimum(self.ever_free + sure, SURE_STEPS, out=self.ever_free, where=sure)
        transient = blocked & (self.ever_free >= SURE_STEPS)
        if b.passable is not None:
            transient |= blocked & block_any(b.passable, k)
        if self.held_until is None or self.held_until.shape != free_now.shape:
            self.held_until = np.zeros(free_now.shape, np.int64)
        transient &= self.held_until <= self.t  # a passage given up on is blocked while it is shut
        if c.transient_cost <= 0:  # off: what is blocked now is blocked
            transient[:] = False
        # the window: the known map and a margin (unknown far away is never planned through)
        x, y, w, h = cv2.boundingRect((~unknown).view(np.uint8))  # the known cells' bounding box
        rows, cols = (np.array([y, y + h - 1]), np.array([x, x + w - 1])) if w else (np.zeros(0, int),) * 2
        extra = [p for p in include if len(p)]
        if extra:
            rc, _ = full.world_to_cell(np.vstack(extra))
            rows, cols = np.concatenate([rows, rc[:, 0]]), np.concatenate([cols, rc[:, 1]])
        m = int(MARGIN / full.resolution) + 1
        (sr, sc), _ = full.world_to_cell(np.array([b.pose.x, b.pose.y]))
        r0 = max(min(rows.min(), sr) - m, 0) if len(rows) else max(sr - m, 0)
        r1 = min(max(rows.max(), sr) + m + 1, full.height) if len(rows) else sr + m + 1
        c0 = max(min(cols.min(), sc) - m, 0) if len(cols) else max(sc - m, 0)
        c1 = min(max(cols.max(), sc) + m + 1, full.width) if len(cols) else sc + m + 1
        # sides rounded up to whole blocks of cells: the window's shape (and its cached graph,
        # ``astar.distance_field``) changes only every few metres of new map
        r1 = min(r0 + -(-(r1 - r0) // WINDOW_STEP) * WINDOW_STEP, full.height)
        c1 = min(c0 + -(-(c1 - c0) // WINDOW_STEP) * WINDOW_STEP, full.width)
        win = (slice(r0, r1), slice(c0, c1))
        spec = GridSpec(full.origin_x + c0 * full.resolution, full.origin_y + r0 * full.resolution,
                        full.resolution, c1 - c0, r1 - r0)  # fmt: skip
        raw, unk, trans = blocked[win].copy(), unknown[win], transient[win]
        self.bumps = [q for q in self.bumps if q[2] > self.t]
        for x, y, _ in self.bumps:  # felt obstacles
            (row, col), inside = spec.world_to_cell(np.array([x, y]))
            if inside:
                raw[row, col] = True
        r = int(math.ceil(c.inflate / spec.resolution))
        disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
        hard = cv2.dilate((raw & ~trans).view(np.uint8), disk).astype(bool)
        soft = cv2.dilate((raw & trans).view(np.uint8), disk).astype(bool) & ~hard
        # the robot may stand inside the inflation (map noise): free its own cell and the raw-free
        # ring round it so that a way out exists
        lr, lc = sr - r0, sc - c0
        a0, a1, b0, b1 = max(lr - 1, 0), lr + 2, max(lc - 1, 0), lc + 2
        hard[a0:a1, b0:b1] = raw[a0:a1, b0:b1] & ~trans[a0:a1, b0:b1]
        hard[lr, lc] = False
        cost = np.where(unk, c.unknown_cost, 1.0)
        cost = np.where(soft, c.transient_cost, cost)
        cost[hard] = np.inf
        # what a view stops at: walls grown by a cell, so that no ray slips diagonally through a
        # one-cell wall of the LiDAR map (rays step a cell at a time)
        occluder = cv2.dilate(blocked[win].view(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
        self._grid = PlanGrid(spec, hard, cost, unk, soft, occluder, ~hard & ~unk & ~soft,
                              (int(lr), int(lc)), (r0, r1, c0, c1), trans)  # fmt: skip
        self._grid_t = self.t
        return self._grid

    def _path_blocked(self, b: Belief) -> bool:
        if not self.path:
            return False
        rc, inside = b.spec.world_to_cell(np.array(self.path[:4]))
        return bool((b.occupancy[rc[inside, 0], rc[inside, 1]] >= self.cfg.occupied_u8).any())

    # ------------------------------------------------------------------ driving
    # pushing without moving: the same counter and felt-obstacle memory as the paper's baseline
    _track_stuck = FrontierBaseline._track_stuck

    def _follow(self, b: Belief) -> int:
        c, pose = self.cfg, b.pose
        while self.path and math.hypot(self.path[0][0] - pose.x, self.path[0][1] - pose.y) < 0.25:
            self.path.pop(0)
        if not self.path:
            self._moving = False
            return int(Action.TURN_LEFT)
        target = self._in_sight(b) if c.sight > 0 else None
        if target is None:
            target = self.path[-1]
            for p in self.path:
                if math.hypot(p[0] - pose.x, p[1] - pose.y) >= c.lookahead:
                    target = p
                    break
        bearing = wrap_angle(math.atan2(target[1] - pose.y, target[0] - pose.x) - pose.yaw)
        front = self._front(b)
        if self.escape and front is None:  # front clear: one step forward before aiming again
            self.escape = self.escape_steps = 0
            self._moving = True
            return int(Action.FORWARD)
        if abs(bearing) > c.aim_tol and not self.escape:
            self._moving = False
            self.waiting = 0
            return int(Action.TURN_LEFT if bearing > 0 else Action.TURN_RIGHT)
        if front is not None:
            if front == "transient" and not self.escape:  # a door that closed, a cart: wait for it
                self.waiting += 1
                self._moving = False
                if self.waiting <= c.door_wait:
                    return int(Action.IDLE)
                self._give_up(b)
                self.waiting, self.path, self.goal = 0, [], None
                self.best_path = math.inf
                return int(Action.TURN_LEFT)
            # turn one way until the front is clear (alternating sides livelocks at a wall's end)
            self._moving = False
            self.path = []
            if not self.escape:
                self.escape = 1 if bearing >= 0 else -1
            self.escape_steps += 1
            if self.escape_steps > 12:  # half a turn without a way out: try the other side
                self.escape, self.escape_steps = -self.escape, 0
            return int(Action.TURN_LEFT if self.escape > 0 else Action.TURN_RIGHT)
        self.escape = self.escape_steps = self.waiting = 0
        self._moving = True
        return int(Action.FORWARD)

    def _give_up(self, b: Belief) -> None:
        """Hold the transient cells just ahead (the shut door it waited at) blocked for
        ``door_retry`` steps: plans go elsewhere, and come back once it is open or the time is up."""
        g, p = self._grid, b.pose
        ys, xs = np.nonzero(g.transient_raw)
        if not len(ys):
            return
        pts = g.spec.cell_to_world(np.stack([ys, xs], axis=1))
        dx, dy = pts[:, 0] - p.x, pts[:, 1] - p.y
        fwd = math.cos(p.yaw) * dx + math.sin(p.yaw) * dy
        lat = -math.sin(p.yaw) * dx + math.cos(p.yaw) * dy
        near = (fwd > 0.0) & (fwd < 1.2) & (np.abs(lat) < 0.8)
        r0, _, c0, _ = g.window
        self.held_until[ys[near] + r0, xs[near] + c0] = self.t + self.cfg.door_retry

    def _in_sight(self, b: Belief):
        """The farthest path point within ``sight`` metres along it that a straight line from the
        robot reaches without crossing a blocked planning cell; None if none."""
        g = self._grid
        if g is None:
            return None
        pose = b.pose
        pts = np.array(self.path)
        along = along_path(pose.x, pose.y, pts)
        pts = pts[along <= max(self.cfg.sight, along[0])]
        n = max(2, int(math.ceil(self.cfg.sight / (g.spec.resolution / 2))))
        u = np.linspace(0.0, 1.0, n)[None, :, None]
        start = np.array([pose.x, pose.y])
        samples = start + u * (pts[:, None, :] - start)
        rc, inside = g.spec.world_to_cell(samples.reshape(-1, 2))
        hit = np.ones(len(rc), dtype=bool)
        hit[inside] = g.blocked[rc[inside, 0], rc[inside, 1]]
        (sr, sc), _ = g.spec.world_to_cell(start)
        hit &= (rc[:, 0] != sr) | (rc[:, 1] != sc)
        clear = np.flatnonzero(~hit.reshape(len(pts), n).any(axis=1))
        return tuple(pts[clear[-1]]) if len(clear) else None

    def _front(self, b: Belief, ahead: float = 0.45, half_width: float = 0.27) -> str | None:
        """What lies in the robot's swept path over the next ``ahead`` metres: None (clear),
        ``"transient"`` (only cells seen free before: a closed door, a cart) or ``"obstacle"``."""
        p = b.pose
        xs, ys = np.meshgrid(np.arange(0.26, 0.26 + ahead, b.spec.resolution / 2),
                             np.arange(-half_width, half_width + 1e-9, b.spec.resolution / 2))  # fmt: skip
        co, si = math.cos(p.yaw), math.sin(p.yaw)
        pts = np.stack([p.x + co * xs - si * ys, p.y + si * xs + co * ys], axis=-1).reshape(-1, 2)
        for bx, by, _ in self.bumps:  # felt obstacles count too
            dx, dy = bx - p.x, by - p.y
            fwd, lat = co * dx + si * dy, -si * dx + co * dy
            if 0.0 < fwd < 0.26 + ahead and abs(lat) < half_width:
                return "obstacle"
        rc, inside = b.spec.world_to_cell(pts)
        occupied = b.occupancy[rc[inside, 0], rc[inside, 1]] >= self.cfg.occupied_u8
        if not occupied.any():
            return None
        g = self._grid
        if g is None:
            return "obstacle"
        grc, gin = g.spec.world_to_cell(pts[inside][occupied])
        near_transient = cv2.dilate(g.transient_raw.view(np.uint8), np.ones((3, 3), np.uint8))
        if gin.all() and near_transient[grc[:, 0], grc[:, 1]].all():
            return "transient"
        return "obstacle"
