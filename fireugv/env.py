"""``FireUGV-v0``: the Gymnasium environment. It wires the parts together and computes nothing.

Observation (``Dict``)

==============  =====================  ==========================================================
key             space                  meaning
==============  =====================  ==========================================================
``occupancy``   Box(0, 255, (64, 64))  uint8 SLAM occupancy, heading-up ego crop (0 free, 128 unknown,
                                       255 occupied), robot at the centre facing the top
``heat``        Box(0, 255, (64, 64))  uint8 heat-grid belief, same crop; remembered heat outside the
                                       window drawn on its border along its bearing; with
                                       ``perception.l_prior`` above ``l_min``, floor the camera never
                                       looked at is faint heat (a memory of what was searched)
``velocity``    Box(-5, 5, (2,))       float32 [m/s, rad/s] wheel-odometry linear and angular velocity
==============  =====================  ==========================================================

Actions: ``Discrete(5)`` = forward, turn_left, turn_right, idle, spray (``fireugv.types.Action``).

Reward (``fireugv.reward``, weights in ``RewardConfig``): +1 for reducing the distance to the nearest
burning fire, +5 per fire extinguished, -0.1 per step, -1 per collision; optionally geodesic
potential-based progress (path lengths round the static building, ``fireugv.geodesic``) and a
search bonus per m^2 first mapped by the LiDAR or first looked over by the camera.

Episode end: terminated when every fire is out; truncated after ``max_steps`` (500).

Options (constructor keywords, the ablations): ``fusion`` (fused / thermal_only / rgb_only / none),
``pose`` (kiss_icp / ground_truth: the labelled oracle), ``smoke`` (emission multiplier), ``doors``
(map / random / open / closed). ``reset(seed=...)`` makes an episode reproducible from
(map set, seed): the map is drawn from the env's generator, the world's streams from the seed.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .config import VECTOR_SIZES, EnvConfig
from .geodesic import GeodesicDistance
from .mapping.estimators import draw_scan, make_pose_estimator
from .mapping.occupancy import OccupancyGrid
from .observation import ObservationBuilder
from .perception.detector import make_detector
from .perception.doors import DoorGrid
from .perception.heat_grid import HeatGrid
from .perception.registration import ThermalRegistration
from .reward import check_reward, episode_end, make_shaping, reached_fire, reward
from .sim.mapfile import load_map
from .sim.sensors import Lidar2D, RgbdCamera, ThermalCamera, WheelOdometry
from .sim.world import World
from .types import Belief


def map_paths(maps) -> list[Path]:
    """A folder of YAMLs, one YAML, or a list of either -> sorted map files."""
    items = maps if isinstance(maps, (list, tuple)) else [maps]
    out: list[Path] = []
    for m in map(Path, items):
        out.extend(sorted(m.glob("*.yaml")) if m.is_dir() else [m])
    if not out:
        raise FileNotFoundError(f"{maps}: no map files")
    return out


def with_options(
    cfg: EnvConfig, fusion=None, pose=None, smoke=None, doors=None, carts=None
) -> EnvConfig:
    """``cfg`` with the ablation options applied (None leaves a field as it is)."""
    r = dataclasses.replace
    if fusion is not None:
        cfg = r(cfg, perception=r(cfg.perception, mode=fusion))
    if pose is not None:
        cfg = r(cfg, mapping=r(cfg.mapping, pose=pose))
    if smoke is not None:
        cfg = r(cfg, sim=r(cfg.sim, smoke=r(cfg.sim.smoke, level=float(smoke))))
    if doors is not None:
        cfg = r(cfg, sim=r(cfg.sim, doors=r(cfg.sim.doors, behaviour=doors)))
    if carts is not None:
        cfg = r(cfg, sim=r(cfg.sim, carts=r(cfg.sim.carts, per_loop=int(carts))))
    return cfg


class FireUGVEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, maps="maps/train", config: EnvConfig | None = None, render_mode: str | None = None,
                 fusion=None, pose=None, smoke=None, doors=None, carts=None):  # fmt: skip
        self.cfg = with_options(config or EnvConfig(), fusion, pose, smoke, doors, carts)
        check_reward(self.cfg.reward)
        self.shaping = make_shaping(self.cfg.reward)  # the progress term of reward.shaping
        self.render_mode = render_mode
        c = self.cfg
        self.specs = [
            load_map(p, c.sim.robot.radius) for p in map_paths(maps)
        ]  # all validated up front
        self._worlds: dict[int, World] = {}
        self._paths: dict[int, GeodesicDistance] = {}  # per map, for geodesic shaping
        self.lidar, self.camera = Lidar2D(c.sim.lidar), RgbdCamera(c.sim.camera)
        self.thermal, self.wheel = ThermalCamera(c.sim.thermal), WheelOdometry(c.sim.odometry)
        self.pose_est = make_pose_estimator(c.mapping)
        self.occupancy = OccupancyGrid(c.mapping)
        self.heat = HeatGrid(c.perception, self.occupancy.spec)
        self.doors = DoorGrid(c.perception, self.occupancy.spec) if c.perception.doors else None
        self.detector = make_detector(c.perception)
        self.builder = ObservationBuilder(c.observation, self.heat.prior_u8, c.max_steps)
        self._registration = None
        n = c.observation.size
        bounds = {"velocity": (-5.0, 5.0), "prev_action": (0.0, 1.0), "time_left": (0.0, 1.0)}
        self.observation_space = spaces.Dict(
            {name: spaces.Box(0, 255, (n, n), np.uint8) for name in c.observation.channels}
            | {name: spaces.Box(*bounds[name], (VECTOR_SIZES[name],), np.float32)
               for name in c.observation.vector}
        )  # fmt: skip
        self.action_space = spaces.Discrete(5)
        self.world: World | None = None

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        index = int(self.np_random.integers(len(self.specs)))
        if options and "map" in options:
            index = [s.name for s in self.specs].index(options["map"])
        self.world = self._worlds.get(index) or self._worlds.setdefault(
            index, World(self.specs[index], self.cfg.sim)
        )
        self.truth = self.world.reset(seed=int(self.np_random.integers(2**31)))
        self.distance = self._fire_distance(index)
        for s in (self.lidar, self.camera, self.thermal, self.wheel):
            s.reset(self.world)
        self.pose_est.reset()
        self.occupancy.reset()
        self.heat.reset()
        if self.doors is not None:
            self.doors.reset()
        self.builder.reset()
        self.metrics = {"map": self.world.spec.name, "fires": len(self.truth.fires.radius), "extinguished": 0,
                        "collisions": 0, "reached_fire": False, "reached_step": -1, "water_used": 0.0,
                        "pose_source": self.pose_est.label, "fusion": self.detector.mode}  # fmt: skip
        obs = self._sense(None)
        return obs, self._info({})

    def step(self, action):
        before = self.truth
        self.truth = self.world.step(int(action))
        obs = self._sense(int(action))
        fresh = (
            self._searched_now
            if self.cfg.reward.explore_source == "camera"
            else self.occupancy.new_cells
        )
        new_area = fresh * self.occupancy.spec.resolution**2
        total, terms = reward(before, self.truth, self.cfg.reward, self.distance, new_area,
                              self.shaping)  # fmt: skip
        terminated, truncated = episode_end(self.truth, self.cfg.max_steps)
        self._record(self.truth)
        return obs, total, terminated, truncated, self._info(terms)

    def belief(self) -> Belief:
        """The robot's belief grids and pose estimate (for the A* baseline; views, not copies)."""
        doors = None if self.doors is None else self.doors.mask()
        return Belief(self.occupancy.as_uint8(), self.heat.as_uint8(), self.occupancy.spec,
                      self.pose_estimate, self.heat.searched, doors, self.last_scan.points(),
                      self.occupancy.seen)  # fmt: skip

    def render(self):
        if self.render_mode == "rgb_array":
            from .mapview import top_down

            return top_down(self.world.spec, self.truth, self.world, self.pose_estimate)
        return None

    def close(self):
        for w in self._worlds.values():
            w.close()
        self._worlds.clear()

    # ------------------------------------------------------------------ wiring
    def _sense(self, action: int | None):
        """Sensors -> pose and occupancy -> (every ``camera_period``) detection and heat -> obs
        (``action``: the one just taken, None at the start)."""
        w, truth = self.world, self.truth
        scan, odom = self.lidar.read(w), self.wheel.read(w)
        self.last_scan = scan
        revision = self.pose_est.revision
        self.pose_estimate = self.pose_est.update(scan, odom, truth.robot_pose)
        draw_scan(self.occupancy, self.pose_est, scan, self.pose_estimate, revision)
        self._searched_now = 0  # heat-grid cells looked at for the first time this step
        if self.detector.sees and truth.step % self.cfg.camera_period == 0:
            rgb = self.camera.read(w)
            th = self.thermal.read(w, rgb)
            if self._registration is None:
                self._registration = ThermalRegistration.from_frames(rgb, th)
            temp, _ = self._registration.register(th.temperature_c, rgb.depth_m)
            self.last_frames = (rgb, th, self.detector.detect(rgb.rgb, temp))
            self.heat.update(
                self.last_frames[2], rgb.depth_m, rgb.intrinsics, rgb.extrinsics, self.pose_estimate
            )
            self._searched_now = self.heat.new_searched
            if self.doors is not None:
                self.doors.update(rgb.rgb, rgb.depth_m, rgb.intrinsics, rgb.extrinsics,
                                  self.pose_estimate)  # fmt: skip
        return self.builder.observe(self.belief(), (odom.v, odom.w), truth.step, action)

    def _fire_distance(self, index: int):
        """The reward's distance to a fire: None (the straight line) or, for a shaping on path
        distances (``path_distance``: geodesic), path lengths around the map's static obstacles (the
        graph built once per map, fields per episode)."""
        if not self.shaping.path_distance:
            return None
        if index not in self._paths:
            self._paths[index] = GeodesicDistance(
                self.world.static_occupancy(), self.world.spec.grid, self.cfg.sim.robot.radius
            )
        self._paths[index].reset(self.truth.fires.position)
        return self._paths[index].distance

    def _record(self, truth) -> None:
        m = self.metrics
        m["extinguished"] += truth.extinguished
        m["collisions"] += int(truth.collided)
        m["water_used"] = truth.water_used
        if not m["reached_fire"] and reached_fire(truth, self.cfg.sim.robot.radius):
            m["reached_fire"], m["reached_step"] = True, truth.step

    def _info(self, terms: dict) -> dict:
        return {**self.metrics, "step": self.truth.step, "burning": self.truth.fires.n_burning,
                "reward_terms": terms}  # fmt: skip
