"""The simulated building: one PyBullet client holding walls, doors, carts, fires, heat sources,
smoke and the robot, stepped once per action.

``World.reset`` draws the episode's fires and the robot's start (``fireugv.sim.episodes``) from
named random streams of its seed; ``World.step`` returns a ``GroundTruth`` snapshot (for reward,
metrics and tests). Sensors (``fireugv.sim.sensors``) read the world to make what a real robot
would measure.
"""

from __future__ import annotations

import logging
import zlib

import cv2
import numpy as np
import pybullet as p

from ..config import SimConfig
from ..errors import ConfigError
from ..geometry import Pose2
from ..grid import GridSpec
from ..types import Action, GroundTruth
from .actors import Cart, Door
from .bodies import compound_boxes, new_client, static_box
from .episodes import EpisodeSampler, actor_exclusion
from .fire import FireModel, flame_rgba, spray_exposure
from .mapfile import MapSpec
from .robot import Robot
from .smoke import SmokeField
from .walls import Box, rasterize_boxes

log = logging.getLogger(__name__)

WALL_RGBA = (0.78, 0.76, 0.72, 1.0)
FLOOR_RGBA = (0.45, 0.43, 0.40, 1.0)
CEILING_RGBA = (0.85, 0.85, 0.83, 1.0)
HEAT_RGBA = {"radiator": (0.92, 0.92, 0.90, 1.0), "machinery": (0.35, 0.42, 0.50, 1.0)}
SMOKE_WALL_FRACTION = 0.5


class World:
    """A map made physical.

    Parameters
    ----------
    spec : a validated map (``load_map``).
    cfg : simulation settings.
    client : an existing ``BulletClient`` (for instrumentation); by default a new ``p.DIRECT`` one.
    """

    def __init__(self, spec: MapSpec, cfg: SimConfig | None = None, client=None):
        self.spec, self.cfg = spec, cfg or SimConfig()
        self.client = client if client is not None else new_client()
        c, wcfg = self.client, self.cfg.world
        self.kind_of: dict[int, str] = {}
        self._build_static()
        self.doors = [Door(c, d, self.cfg.doors) for d in spec.doors]
        n = self.cfg.carts.per_loop
        if n < 1:
            raise ConfigError(f"carts.per_loop: expected >= 1, got {n}")
        self._cart_loops = [[Cart(c, s, self.cfg.carts) for _ in range(n)] for s in spec.carts]
        self.carts = [k for loop in self._cart_loops for k in loop]
        for loop in self._cart_loops:  # each cart keeps behind the next one on its loop
            for j, k in enumerate(loop if n > 1 else ()):
                k.ahead = loop[(j + 1) % n]
        self.robot = Robot(c, self.cfg.robot, self.cfg.physics)
        for d in self.doors:
            self.kind_of[d.body] = "door"
        for k in self.carts:
            self.kind_of[k.body] = "cart"
        self.kind_of[self.robot.body] = "robot"
        self.fires = FireModel(self.cfg.fire)
        self.fire_bodies: list[int] = []
        self._shape_cache: dict[int, tuple[int, int]] = {}
        self._flame_rgba: list[tuple] = []
        self.smoke = self._build_smoke()
        actors = actor_exclusion(self.carts, self.doors, spec)  # no fire or spawn there
        self.sampler = EpisodeSampler(spec, self.cfg, actors, self.static_occupancy())
        self.temperature = np.full(64, wcfg.ambient, dtype=np.float32)  # [degC] by body id + 1
        # [0-255 RGB] colour of self-luminous bodies (burning flames) by body id + 1; -1 = lit normally
        self.glow = np.full((64, 3), -1.0, dtype=np.float32)
        for body, t in self._heat_temps.items():
            self._set_temperature(body, t)
        self._root = np.random.SeedSequence(0)
        self._truth: GroundTruth | None = None

    # ---------------------------------------------------------------- building
    def _build_static(self) -> None:
        c, spec, w = self.client, self.spec, self.cfg.world
        xmin, xmax, ymin, ymax = spec.grid.extent
        cx, cy, sx, sy = (xmin + xmax) / 2, (ymin + ymax) / 2, xmax - xmin, ymax - ymin
        half = (sx / 2 + 1, sy / 2 + 1, 0.01)
        self.floor = static_box(c, half, (cx, cy, -0.01), 0.0, FLOOR_RGBA, False)
        self.ceiling = static_box(c, half, (cx, cy, w.wall_height + 0.01), 0.0, CEILING_RGBA, False)
        t = 0.2  # boundary walls just outside the map keep the robot in it
        rim = [
            Box(cx, ymin - t / 2, sx + 2 * t, t), Box(cx, ymax + t / 2, sx + 2 * t, t),
            Box(xmin - t / 2, cy, t, sy), Box(xmax + t / 2, cy, t, sy),
        ]  # fmt: skip
        boxes = list(spec.walls) + rim
        self.wall_bodies = compound_boxes(c, boxes, w.wall_height, WALL_RGBA)
        for b in self.wall_bodies:
            self.kind_of[b] = "wall"
        self._heat_temps: dict[int, float] = {}
        self.heat_bodies = []
        for h in spec.heat_sources:
            rgba = HEAT_RGBA.get(h.kind, HEAT_RGBA["machinery"])
            body = static_box(
                c, (h.w / 2, h.h / 2, h.height / 2), (h.cx, h.cy, h.height / 2), 0.0, rgba
            )
            self.heat_bodies.append(body)
            self.kind_of[body] = "heat_source"
            self._heat_temps[body] = h.temperature

    def _build_smoke(self) -> SmokeField:
        g = self.spec.grid
        xmin, xmax, ymin, ymax = g.extent
        sg = GridSpec.covering(xmin, ymin, xmax, ymax, self.cfg.smoke.cell)
        fine = self.spec.occupancy.astype(np.float32)
        share = cv2.resize(fine, (sg.width, sg.height), interpolation=cv2.INTER_AREA)
        return SmokeField(sg, share > SMOKE_WALL_FRACTION, self.spec.smoke, self.cfg.smoke)

    def _fire_shapes(self, radius: float) -> tuple[int, int]:
        key = int(round(radius / 0.05))
        if key not in self._shape_cache:
            r, f = max(key, 1) * 0.05, self.cfg.fire
            col = self.client.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=f.height)
            vis = self.client.createVisualShape(
                p.GEOM_CYLINDER, radius=r, length=f.flame_height, rgbaColor=(1, 0.6, 0.1, 1),
                visualFramePosition=(0, 0, (f.flame_height - f.height) / 2),
            )  # fmt: skip
            self._shape_cache[key] = (col, vis)
        return self._shape_cache[key]

    def _set_temperature(self, body: int, t: float) -> None:
        if body + 1 >= len(self.temperature):
            grown = np.full(2 * (body + 1), self.cfg.world.ambient, dtype=np.float32)
            grown[: len(self.temperature)] = self.temperature
            self.temperature = grown
            glow = np.full((len(grown), 3), -1.0, dtype=np.float32)
            glow[: len(self.glow)] = self.glow
            self.glow = glow
        self.temperature[body + 1] = t

    # ---------------------------------------------------------------- episodes
    def rng(self, name: str) -> np.random.Generator:
        """The episode's random stream called ``name`` (each consumer has its own)."""
        key = self._root.spawn_key + (zlib.crc32(name.encode()),)
        return np.random.default_rng(np.random.SeedSequence(self._root.entropy, spawn_key=key))

    def reset(self, seed: int | None = None) -> GroundTruth:
        """Start an episode: new fires from the map's zones, robot at a spawn, doors and carts placed.

        ``seed`` fixes the episode; ``None`` continues the world's own sequence of episodes.
        """
        self._root = np.random.SeedSequence(seed) if seed is not None else self._root.spawn(1)[0]
        self._rng_doors = self.rng("doors")
        self.step_count, self.time_s = 0, 0.0
        self.water_used = 0.0
        self.set_fires(*self.sampler.fires(self.rng("fires")))
        f, streams = self.fires, (self.rng("curriculum"), self.rng("spawn_near"), self.rng("spawn"))
        self.robot.place(self.sampler.start_pose(f.position, f.radius, *streams))
        for d in self.doors:
            d.reset(self._rng_doors)
        rng = self.rng("carts")
        for (
            first,
            *rest,
        ) in self._cart_loops:  # the others on a loop follow the first, evenly spaced
            first.reset(rng, self.robot)
            for j, k in enumerate(rest, 1):
                k.reset(rng, self.robot, first.s + j * k.loop_length / (len(rest) + 1))
        self.smoke.reset()
        for _ in range(self.cfg.smoke.initial_steps):
            self._step_smoke()
        self._sync_fires()
        self._truth = self._snapshot(False, None, 0, False)
        return self._truth

    def set_fires(self, position: np.ndarray, radius: np.ndarray, intensity: np.ndarray) -> None:
        """Replace the episode's fires: (n, 2) [m], (n,) [m], (n,) [-]. For scenarios and tests."""
        for body in self.fire_bodies:
            self.client.removeBody(body)
            self.temperature[body + 1] = self.cfg.world.ambient
            self.glow[body + 1] = -1.0
            self.kind_of.pop(body, None)
        self.fires.reset(position, radius, intensity)
        self.fire_bodies, self._flame_rgba = [], []
        for (x, y), r in zip(self.fires.position, self.fires.radius):
            col, vis = self._fire_shapes(r)
            body = self.client.createMultiBody(
                0.0, col, vis, basePosition=(x, y, self.cfg.fire.height / 2)
            )
            self.fire_bodies.append(body)
            self.kind_of[body] = "fire"
            self._flame_rgba.append(None)
        if self._truth is not None:
            self._sync_fires()
            self._truth = self._snapshot(False, None, 0, False)

    # ---------------------------------------------------------------- stepping
    def step(self, action: int) -> GroundTruth:
        """Apply one action for ``control_dt`` seconds and return what really happened."""
        if self._truth is None:
            raise RuntimeError("World.step called before reset()")
        dt = self.cfg.physics.control_dt
        hit = self.robot.drive(action, dt)
        spraying = int(action) == Action.SPRAY and self.water_left > 0
        exposure = self._exposure() if spraying else np.zeros(len(self.fire_bodies))
        if spraying:
            self.water_used += min(self.cfg.spray.flow * dt, self.water_left)
        extinguished = self.fires.step(dt, exposure)
        self.step_count += 1
        self.time_s = self.step_count * dt
        for d in self.doors:
            d.update(self.time_s, dt, self._rng_doors, self.robot)
        for k in self.carts:
            k.update(dt, self.robot)
        self._step_smoke()
        self._sync_fires()
        self._truth = self._snapshot(hit is not None, self.kind_of.get(hit), extinguished, spraying)
        return self._truth

    def place_robot(self, pose: Pose2) -> None:
        """Put the robot at ``pose`` (world frame), at rest. For scenarios and tests."""
        self.robot.place(pose)
        self._truth = self._snapshot(False, None, 0, False)

    @property
    def water_left(self) -> float:
        return max(self.cfg.spray.tank - self.water_used, 0.0)

    def nozzle_pose(self) -> Pose2:
        return self.robot.pose.compose(Pose2(self.cfg.robot.radius, 0.0, 0.0))

    def _exposure(self) -> np.ndarray:
        f, nozzle = self.fires, self.nozzle_pose()
        exposure = spray_exposure(nozzle, f.position, f.radius, self.cfg.spray) * f.burning
        idx = np.nonzero(exposure)[0]
        if len(idx):  # line of sight: the first thing on the way must be the fire itself
            h = self.cfg.robot.height
            starts = [(nozzle.x, nozzle.y, h)] * len(idx)
            ends = [(f.position[i, 0], f.position[i, 1], self.cfg.fire.height / 2) for i in idx]
            for i, hit in zip(idx, self.client.rayTestBatch(starts, ends)):
                if hit[0] not in (-1, self.fire_bodies[i]):
                    exposure[i] = 0.0
        return exposure

    def _step_smoke(self) -> None:
        f = self.fires
        self.smoke.step(self.cfg.physics.control_dt, f.position[f.burning], f.intensity[f.burning])

    def _sync_fires(self) -> None:
        """Flame colours and temperatures follow the fires' intensities."""
        f, amb = self.fires, self.cfg.world.ambient
        for i, body in enumerate(self.fire_bodies):
            rgba = tuple(round(v, 2) for v in flame_rgba(f.intensity[i], bool(f.burning[i])))
            if rgba != self._flame_rgba[i]:
                self.client.changeVisualShape(body, -1, rgbaColor=rgba)
                self._flame_rgba[i] = rgba
            hot = amb + f.intensity[i] * self.cfg.fire.temperature if f.burning[i] else amb + 15.0
            self._set_temperature(body, hot)
            self.glow[body + 1] = np.array(rgba[:3]) * 255.0 if f.burning[i] else -1.0

    def _snapshot(
        self, collided: bool, kind: str | None, extinguished: int, spraying: bool
    ) -> GroundTruth:
        r = self.robot
        return GroundTruth(
            step=self.step_count,
            time_s=self.time_s,
            robot_pose=r.pose,
            robot_velocity=(r.v, r.w),
            collided=collided,
            collision_with=kind,
            fires=self.fires.truth(),
            extinguished=extinguished,
            spraying=spraying,
            water_used=self.water_used,
            water_left=self.water_left,
            doors_open=np.array([d.open_frac for d in self.doors]),
            cart_poses=np.array([k.pose_at(k.s) for k in self.carts]).reshape(-1, 3),
        )

    # ---------------------------------------------------------------- ground truth
    def truth(self) -> GroundTruth:
        if self._truth is None:
            raise RuntimeError("World.truth called before reset()")
        return self._truth

    def true_occupancy(self) -> np.ndarray:
        """(H, W) bool on the map grid: walls, heat sources, closed door leaves, carts and fires now."""
        dt = self.cfg.doors.thickness
        boxes = []
        for d in self.doors:
            x, y, yaw = d.leaf_pose(d.open_frac)
            boxes.append(Box(x, y, d.spec.width, dt, yaw))
        for k in self.carts:
            x, y, yaw = k.pose_at(k.s)
            boxes.append(Box(x, y, k.spec.length, k.spec.width, yaw))
        occ = self.spec.occupancy | rasterize_boxes(boxes, self.spec.grid)
        xs, ys = self.spec.grid.cell_centers()
        for (px, py), pr in zip(self.fires.position, self.fires.radius):
            occ |= np.hypot(xs[None, :] - px, ys[:, None] - py) <= pr
        return occ

    def static_occupancy(self) -> np.ndarray:
        """(H, W) bool on the map grid: what never moves. Walls, heat sources and the leaves of doors
        held open or shut; doors that open and close count as open gaps; no carts, no fires."""
        held = {"open": 1.0, "closed": 0.0}
        boxes = []
        for d in self.doors:
            if d.mode in held:
                x, y, yaw = d.leaf_pose(held[d.mode])
                boxes.append(Box(x, y, d.spec.width, self.cfg.doors.thickness, yaw))
        return self.spec.occupancy | rasterize_boxes(boxes, self.spec.grid)

    def num_bodies(self) -> int:
        return self.client.getNumBodies()

    def close(self) -> None:
        if self.client is not None:
            self.client.disconnect()
            self.client = None
