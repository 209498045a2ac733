"""Frozen configuration: one dataclass per subsystem, composed into ``SimConfig``.

Every field is typed, defaulted, and documented with its unit. Presets in ``configs/*.yaml`` override
fields only (``load_config``); an unknown field is an error naming it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import ConfigError


@dataclass(frozen=True)
class PhysicsConfig:
    control_dt: float = 0.25
    """[s] duration of one control step (one action)"""
    max_substep_m: float = 0.04
    """[m] longest robot displacement between two collision checks (no tunnelling)"""


@dataclass(frozen=True)
class RobotConfig:
    radius: float = 0.25
    """[m] radius of the cylindrical footprint (0.5 m across)"""
    height: float = 0.3
    """[m] height of the body (the LiDAR sits above it)"""
    max_speed: float = 0.8
    """[m/s] forward speed commanded by ``forward``"""
    turn_rate: float = 1.2
    """[rad/s] yaw rate commanded by ``turn_left`` / ``turn_right``"""
    max_accel: float = 4.0
    """[m/s^2] linear acceleration limit"""
    max_yaw_accel: float = 12.0
    """[rad/s^2] angular acceleration limit"""


@dataclass(frozen=True)
class SprayConfig:
    range: float = 1.5
    """[m] reach of the water mist, measured from the nozzle to the fire's edge"""
    half_angle: float = math.radians(30.0)
    """[rad] half-angle of the spray cone ahead of the robot"""
    tank: float = 200.0
    """[l] water tank; ``inf`` for an unlimited supply"""
    flow: float = 1.0
    """[l/s] water used while spraying"""


@dataclass(frozen=True)
class FireConfig:
    growth_rate: float = 0.03
    """[1/s] logistic growth rate of an unattended fire's intensity"""
    suppression_rate: float = 0.35
    """[1/s] intensity removed per second under full spray exposure"""
    extinguish_threshold: float = 0.08
    """[-] intensity below which a fire counts as dropping"""
    sustain_steps: int = 3
    """[steps] consecutive steps below the threshold after which the fire is out"""
    temperature: float = 600.0
    """[degC] flame temperature above ambient at intensity 1"""
    height: float = 0.4
    """[m] height of the burning object (solid, seen by LiDAR)"""
    flame_height: float = 0.9
    """[m] height of the flame body the cameras see"""
    min_spawn_distance: float = 2.0
    """[m] robot spawn must be at least this far from every fire's edge"""
    spawn_near_fire: float = 0.0
    """[-] chance that an episode starts near a fire instead of in a spawn zone: at a free cell whose
    path length to a random fire's edge is in [min_spawn_distance, spawn_near_distance]. A training
    curriculum (``train.spawn_near_fire`` sets it for the training envs only); 0 = the map's zones"""
    spawn_near_distance: float = 5.0
    """[m] farthest path length to the fire's edge of a near-fire spawn"""


@dataclass(frozen=True)
class SmokeConfig:
    cell: float = 0.25
    """[m] cell size of the smoke density grid"""
    level: float = 1.0
    """[-] multiplier on every map's emission (0 = no smoke; the smoke ablation)"""
    extinction_rgb: float = 1.2
    """[1/m] visible-light extinction per unit density"""
    extinction_thermal: float = 0.08
    """[1/m] long-wave-infrared extinction per unit density (LWIR sees through smoke)"""
    temperature: float = 35.0
    """[degC] temperature of the smoke itself"""
    max_density: float = 3.0
    """[-] cap on density (dense smoke saturates)"""
    initial_steps: int = 0
    """[steps] smoke steps run at reset so an episode can start in developed smoke"""


@dataclass(frozen=True)
class DoorConfig:
    move_time: float = 1.5
    """[s] time for a door to go from closed to open"""
    thickness: float = 0.06
    """[m] thickness of a door leaf"""
    height: float = 2.0
    """[m] height of a door leaf"""
    behaviour: str = "map"
    """``map`` (as each door says), ``random``, ``open`` or ``closed``: the doors ablation"""


@dataclass(frozen=True)
class CartConfig:
    height: float = 0.9
    """[m] height of a cart"""
    clearance: float = 0.05
    """[m] a cart waits rather than come closer than this to the robot"""
    speed_scale: float = 1.0
    """[-] multiplier on every cart's speed"""
    per_loop: int = 1
    """[-] carts on each of the map's cart loops, spaced evenly round it (the robustness test's "more
    carts"); a cart waits behind the one ahead of it as it waits for the robot"""


@dataclass(frozen=True)
class WorldConfig:
    ambient: float = 20.0
    """[degC] temperature of walls, floor and every body without its own"""
    wall_height: float = 2.0
    """[m] height of walls"""


@dataclass(frozen=True)
class LidarConfig:
    beams: int = 180
    """[-] beams over the field of view"""
    fov: float = 2.0 * math.pi
    """[rad] angular field of view, centred ahead"""
    max_range: float = 8.0
    """[m] maximum range; no return beyond"""
    min_range: float = 0.05
    """[m] returns closer than this are dropped"""
    height: float = 0.35
    """[m] scan plane height (above the robot body)"""
    noise_std: float = 0.01
    """[m] Gaussian range noise"""
    dropout: float = 0.01
    """[-] probability that a beam returns nothing (NaN)"""
    threads: int = 0
    """[-] threads for ``rayTestBatch`` (0 = Bullet's default pool)"""
    smoke_noise_std: float = 0.0
    """[m per unit optical depth] extra range noise in smoke (0 = LiDAR unaffected)"""


@dataclass(frozen=True)
class CameraConfig:
    width: int = 64
    """[px] RGB-D image width (TinyRenderer costs ~0.4 us per pixel: bench_world.py)"""
    height: int = 48
    """[px] RGB-D image height"""
    fov_deg: float = 70.0
    """[deg] vertical field of view"""
    near: float = 0.05
    """[m] near clip plane"""
    far: float = 12.0
    """[m] far clip plane; pixels with nothing closer read ``far``"""
    mount_x: float = 0.22
    """[m] forward offset of the camera from the robot centre"""
    mount_y: float = 0.0
    """[m] leftward offset"""
    mount_z: float = 0.45
    """[m] height"""
    pitch_deg: float = -8.0
    """[deg] pitch (negative looks down)"""
    noise_std: float = 2.0
    """[intensity levels] Gaussian pixel noise (0-255 scale)"""
    smoke_color: tuple[int, int, int] = (170, 170, 170)
    """[RGB] colour light scattered by smoke tends to"""


@dataclass(frozen=True)
class ThermalConfig:
    width: int = 40
    """[px] thermal image width (lower resolution than RGB)"""
    height: int = 30
    """[px] thermal image height"""
    fov_deg: float = 60.0
    """[deg] vertical field of view"""
    mount_x: float = 0.22
    """[m] forward offset (same head as the RGB camera)"""
    mount_y: float = -0.04
    """[m] leftward offset: 4 cm to the right of the RGB camera"""
    mount_z: float = 0.45
    """[m] height"""
    pitch_deg: float = -8.0
    """[deg] pitch"""
    far: float = 12.0
    """[m] far plane"""
    noise_std: float = 0.3
    """[K] temporal noise (NETD)"""
    blur_sigma: float = 0.7
    """[px] optical blur"""
    max_temperature: float = 650.0
    """[degC] the sensor saturates here"""
    source: str = "render"
    """where its view of the scene comes from: ``render`` (its own render) or ``rgb`` (the RGB
    frame's depth and segmentation reprojected: one render per step, silhouettes within 0.4 px;
    ``sim.sensors.RgbReprojection``)"""


@dataclass(frozen=True)
class OdometryConfig:
    trans_noise: float = 0.02
    """[-] std of each step's distance error, relative to the distance"""
    rot_noise: float = 0.02
    """[-] std of each step's heading error, relative to the angle turned"""
    rot_per_trans_noise: float = 0.01
    """[rad/m] heading error per metre travelled (wheel slip)"""
    scale_bias_std: float = 0.01
    """[-] per-episode wheel-radius error (systematic drift)"""


@dataclass(frozen=True)
class ScanMatchConfig:
    """Point-to-line scan-to-map odometry (``mapping.pose: point_to_line``,
    ``fireugv.mapping.scanmatch``; the pose graph's front-end with ``graph.front_end``)."""

    window: int = 40
    """[scans] the local map holds this many of the latest scans added to it"""
    add_dist: float = 0.1
    """[m] a scan joins the local map after this much motion since the last one that did ..."""
    add_yaw: float = 0.05
    """[rad] ... or this much turning"""
    voxel: float = 0.05
    """[m] the scan and the local map keep one point per cell of this size"""
    iterations: int = 15
    """[-] ICP iterations, the correspondence radius shrinking from ``max_dist``"""
    max_dist: float = 0.5
    """[m] the first iteration's correspondence radius (how far the wheels' prediction may be off)"""
    min_fitness: float = 0.3
    """[-] a match with fewer inliers (both ways) is not used: the pose follows the wheels"""


@dataclass(frozen=True)
class PoseGraphConfig:
    """The pose-graph back-end (``mapping.pose: pose_graph``, ``fireugv.mapping.posegraph``):
    keyframes, loop-closure search and verification, and the odometry edges' noise."""

    front_end: str = "kiss_icp"
    """the odometry between keyframes: ``kiss_icp`` or ``point_to_line``"""
    keyframe_dist: float = 0.5
    """[m] a new keyframe after this much travel since the last one"""
    keyframe_yaw: float = 0.35
    """[rad] or after this much turning"""
    cloud_voxel: float = 0.05
    """[m] a keyframe's cloud keeps one point per cell of this size"""
    submap_keyframes: int = 2
    """[-] a loop candidate's cloud is its keyframe's and this many neighbours' on either side"""
    min_travel: float = 8.0
    """[m] a loop joins keyframes at least this far apart along the path driven"""
    search_radius: float = 2.0
    """[m] keyframes this close to the current estimate are loop candidates ..."""
    search_per_m: float = 0.05
    """[-] ... the radius growing by this much per metre driven since the candidate (drift)"""
    context_range: float = 8.0
    """[m] the Scan Context descriptor covers the returns this close to the keyframe"""
    context_candidates: int = 3
    """[-] the best Scan Context matches anywhere on the path are candidates too"""
    min_similarity: float = 0.6
    """[-] a Scan Context match below this similarity is no candidate"""
    min_fitness: float = 0.7
    """[-] ICP verification: least share of inliers, both ways (``loops.icp_2d``)"""
    max_rmse: float = 0.05
    """[m] ICP verification: largest point-to-line RMS error of the inliers"""
    inlier_m: float = 0.1
    """[m] a point within this of the other cloud's surface is an inlier"""
    cooldown: int = 5
    """[keyframes] after an accepted loop, the next search waits this many keyframes"""
    robust_kernel: float = 1.0
    """[sigmas] Cauchy kernel scale on loop edges: a wrong loop that passed verification pulls
    weakly"""
    loop_min_std: tuple[float, float, float] = (0.02, 0.02, 0.01)
    """[m, m, rad] least std of a loop edge (ICP's point-to-line covariance is optimistic)"""
    odom_trans_std: float = 0.02
    """[-] odometry edge: translation std relative to the distance between the keyframes (the
    front-end's drift rate, not the wheels')"""
    odom_rot_std: float = 0.02
    """[-] odometry edge: heading std relative to the angle turned"""
    odom_rot_per_m: float = 0.005
    """[rad/m] odometry edge: heading std per metre"""
    odom_min_std: float = 0.005
    """[m or rad] odometry edge: least std of each component"""


@dataclass(frozen=True)
class MappingConfig:
    """SLAM: kiss-icp scan-to-map odometry and the log-odds occupancy grid (``fireugv.mapping``)."""

    pose: str = "kiss_icp"
    """``kiss_icp`` (estimated), ``point_to_line`` (point-to-line ICP to a local map of recent
    scans), ``pose_graph`` (``graph.front_end`` with keyframes and loop closure), ``ground_truth``
    (the labelled oracle ablation) or ``wheel_odometry`` (the drifting baseline)"""
    cell: float = 0.1
    """[m] occupancy / heat grid cell"""
    size: float = 64.0
    """[m] side of the square belief grids, centred on the robot's start"""
    voxel_size: float = 0.25
    """[m] kiss-icp voxel size (0.2-0.3 m best on the Intel Research Lab log; 0.05 m worst)"""
    max_range: float = 8.0
    """[m] kiss-icp max range (the LiDAR's)"""
    min_range: float = 0.1
    """[m] kiss-icp min range"""
    initial_threshold: float = 0.1
    """[m] kiss-icp adaptive threshold start (0.5 helped on the Intel log; with the wheel prior
    0.1 beat 0.5 / 0.2 in bench_slam on train/val: 2.6 vs 3.1 cm ATE, early slides gone)"""
    min_motion_th: float = 0.01
    """[m] kiss-icp minimum motion for the adaptive threshold"""
    max_points_per_voxel: int = 20
    """[-] kiss-icp local-map points kept per voxel"""
    icp_threads: int = 1
    """[-] kiss-icp threads (1: one core per environment; 0 = all cores)"""
    min_points: int = 20
    """[-] a scan with fewer finite returns is not registered: the pose follows wheel odometry"""
    densify_step: float = 0.05
    """[m] points added along the surface between neighbouring returns (0 = raw returns only)"""
    densify_max_gap: float = 0.5
    """[m] neighbouring returns farther apart than this are not joined (a doorway, an edge)"""
    point_std: float = 0.05
    """[m] point-to-line error assumed per return in the ICP's information (bench_slam on train/val)"""
    prior_trans_std: float = 0.03
    """[-] wheel-odometry prior: translation std per step, relative to the distance. The prior_*
    fields describe the robot's odometry (here sim ``OdometryConfig``'s, rounded up): set them
    from its real noise, since too confident a prior lets the wheels' drift into the map"""
    prior_rot_std: float = 0.03
    """[-] wheel-odometry prior: heading std per step, relative to the angle turned"""
    prior_rot_per_m: float = 0.01
    """[rad/m] wheel-odometry prior: heading std per metre travelled"""
    prior_min_trans: float = 0.002
    """[m] wheel-odometry prior: least translation std per step"""
    prior_min_rot: float = 0.002
    """[rad] wheel-odometry prior: least heading std per step"""
    scale_prior_steps: float = 5.0
    """[steps] weight of the wheel-scale estimate's prior (1), in well-observed steps (5 beat 2,
    20 and 100 in bench_slam on train/val, seeds 0-2)"""
    l_occ: float = 1.2
    """[-] log-odds added at a beam's end point (two hits turn a surely-free cell occupied)"""
    l_free: float = -0.4
    """[-] log-odds added along a beam"""
    l_min: float = -2.0
    """[-] clamp: a free cell turns occupied again after a few hits"""
    l_max: float = 2.0
    """[-] clamp: a ghost (cart gone) clears after l_max / -l_free = 5 see-through scans"""
    icp: ScanMatchConfig = field(default_factory=ScanMatchConfig)
    """the point-to-line odometry's settings (``pose: point_to_line``, ``graph.front_end``)"""
    graph: PoseGraphConfig = field(default_factory=PoseGraphConfig)
    """the pose-graph back-end's settings (used by ``pose: pose_graph``)"""


@dataclass(frozen=True)
class PerceptionConfig:
    """RGB-thermal fire detection and the world-frame heat grid (``fireugv.perception``)."""

    mode: str = "fused"
    """``fused``, ``thermal_only``, ``rgb_only`` or ``none`` (the fusion ablations)"""
    hot_c: float = 55.0
    """[degC] temperature at which the thermal cue reaches 0.5 (low, to keep weak fires in smoke)"""
    hot_scale_c: float = 12.0
    """[degC] width of the thermal cue's logistic"""
    contrast_c: float = 25.0
    """[degC] contrast over the scene's 20th-percentile temperature at which that cue reaches 0.5"""
    flame_hue_max: float = 50.0
    """[deg] flame colours have hue in [0, this]"""
    flame_sat_min: float = 0.55
    """[-] ... saturation above this"""
    flame_val_min: float = 0.6
    """[-] ... and value above this"""
    fused_hot_c: float = 130.0
    """[degC] fused: not flame-coloured (smoke, or a radiator) needs this much heat to be fire"""
    threshold: float = 0.5
    """[-] a pixel is a detection above this fire probability"""
    max_range: float = 8.0
    """[m] pixels farther than this do not update the heat grid"""
    clear_height: float = 0.8
    """[m] a view passing this low over a cell shows there is no fire in it"""
    l_hit: float = 1.2
    """[-] heat-grid log-odds per frame at a cell seen as fire with probability 1"""
    l_miss: float = -0.6
    """[-] heat-grid log-odds per frame at a cell seen as not fire"""
    l_min: float = -2.0
    """[-] clamp (an extinguished fire fades within a few frames)"""
    l_max: float = 4.0
    """[-] clamp (a seen fire is remembered while out of view)"""
    l_prior: float = -2.0
    """[-] log-odds of a cell the camera never looked at, in [l_min, 0); at ``l_min`` (the default)
    unseen and seen-clear look the same. Above ``l_min`` the heat grid remembers where the robot has searched: a cell
    looked at once drops to ``l_min``, so the heat crop shows the floor still to be searched"""
    doors: bool = True
    """map the door leaves the RGB camera sees (``fireugv.perception.doors``) into the belief's
    ``passable`` mask: a shut door is wall to the LiDAR, so planners need it to search behind one"""
    door_hue: tuple[float, float] = (10.0, 40.0)
    """[deg] door-leaf colour: hue range (the simulator's brown leaves are at 26 deg)"""
    door_sat_min: float = 0.45
    """[-] ... saturation above this (walls, floor and carts' shading stay under 0.2; leaves 0.6)"""
    door_val_max: float = 0.7
    """[-] ... value below this (flames glow at full value)"""
    door_range: float = 6.0
    """[m] door pixels farther than this are not mapped"""
    door_z: tuple[float, float] = (0.15, 1.9)
    """[m] door pixels are mapped only between these heights (not the floor, not over a leaf)"""
    door_frames: int = 2
    """[-] a cell is a door cell once door pixels landed in it in this many frames"""
    door_grow: float = 0.1
    """[m] door cells grow by this, so the LiDAR's hits on the leaf fall in the mask"""


VECTOR_SIZES = {"velocity": 2, "prev_action": 5, "time_left": 1}
"""the observation's vector inputs (``ObservationConfig.vector``) and their lengths"""


@dataclass(frozen=True)
class ObservationConfig:
    """The egocentric observation (``fireugv.observation``)."""

    size: int = 64
    """[cells] side of the square ego crops"""
    cell: float = 0.125
    """[m] cell of the crops: 64 x 0.125 m = an 8 m window, 4 m ahead of the robot"""
    border_heat: bool = True
    """project remembered heat outside the window onto its border along its bearing"""
    heat_threshold: float = 0.5
    """[-] heat-grid probability above which a cell outside the window shows on the border"""
    heat_crop: str = "linear"
    """how a heat-crop pixel reads the grid: "linear" (bilinear at its centre) or "max" (bilinear
    over the grid's maximum within a pixel's half-diagonal, so a lone hot cell keeps its full heat
    in at least one pixel): "linear" 0.125 m pixels over 0.1 m cells show a fire first seen as 0-3
    pixels at A*'s threshold (results/diagnostics/policy_trace)"""
    channels: tuple[str, ...] = ("occupancy", "heat")
    """the grid channels, in the network's input order (``fireugv.channels``), each ``size x size``
    uint8, heading-up, the robot at the centre: "occupancy" and "heat" (the local window of ``cell``,
    the paper's two), "coarse_occupancy", "coarse_heat", "coarse_unsearched" (floor the camera has not
    looked at) and "trail" (how recently the robot was in each cell) over ``coarse_cell``, and
    "cost_to_go" (path length over the belief to the nearest floor still to search, falling toward
    it)"""
    vector: tuple[str, ...] = ("velocity",)
    """the vector inputs, joined in order before the dense layers: "velocity" (v [m/s], w [rad/s]),
    "prev_action" (the last action, one-hot over the 5), "time_left" (the fraction of the episode's
    steps still to go)"""
    coarse_cell: float = 0.5
    """[m] cell of the coarse channels: 64 x 0.5 m = a 32 m window, the largest building and more"""
    trail_steps: int = 200
    """[steps] the trail channel's memory: a cell the robot is in reads 255, fading linearly to 0 over
    this many steps"""

    @property
    def vector_size(self) -> int:
        """The length of the joined vector inputs (``VECTOR_SIZES``); an unknown name is a
        ``ConfigError``."""
        unknown = [v for v in self.vector if v not in VECTOR_SIZES]
        if unknown:
            raise ConfigError(f"env.observation.vector: {unknown} not among {', '.join(VECTOR_SIZES)}")
        return sum(VECTOR_SIZES[v] for v in self.vector)
    border_search: bool = False
    """mark on the heat crop's border the bearing at which the shortest known-free path to the
    nearest floor still to search (a frontier, or floor the camera never looked at) leaves the
    window (``fireugv.mapping.frontier``), with the heat unsearched floor has in the crop (needs
    perception.l_prior above l_min): beyond the window the agent otherwise has no memory of where
    it has not searched"""


@dataclass(frozen=True)
class RewardConfig:
    """Reward weights: the paper's defaults (``fireugv.reward``)."""

    progress: float = 1.0
    """[-] for a step that reduces the distance to the nearest burning fire"""
    progress_epsilon: float = 0.01
    """[m] the least reduction that counts as progress"""
    extinguish: float = 5.0
    """[-] per fire put out"""
    step: float = -0.1
    """[-] every step"""
    collision: float = -1.0
    """[-] per step with a collision"""
    explore: float = 0.0
    """[1/m^2] per m^2 the LiDAR map sees for the first time in the episode (a search bonus, bounded
    by the building's area; 0 = the paper's reward)"""
    explore_source: str = "lidar"
    """what ``explore`` counts: ``lidar`` (cells the occupancy grid sees first) or ``camera``
    (floor the camera looks over first: the heat grid's ``searched`` cells; finding a fire takes
    looking, and LiDAR maps a room through its doorway). Perception mode ``none`` looks at nothing:
    there ``camera`` pays nothing"""
    shaping: str = "paper"
    """``paper`` (+progress for getting closer, straight-line) or ``geodesic`` (potential-based:
    progress * (d_before - gamma * d_after) on path distances, which leaves the optimal policy unchanged)"""
    gamma: float = 0.99
    """[-] discount of the potential-based shaping"""


@dataclass(frozen=True)
class SimConfig:
    """Everything the simulated building and its raw sensors need."""

    physics: PhysicsConfig = field(default_factory=PhysicsConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    spray: SprayConfig = field(default_factory=SprayConfig)
    fire: FireConfig = field(default_factory=FireConfig)
    smoke: SmokeConfig = field(default_factory=SmokeConfig)
    doors: DoorConfig = field(default_factory=DoorConfig)
    carts: CartConfig = field(default_factory=CartConfig)
    world: WorldConfig = field(default_factory=WorldConfig)
    lidar: LidarConfig = field(default_factory=LidarConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    thermal: ThermalConfig = field(default_factory=ThermalConfig)
    odometry: OdometryConfig = field(default_factory=OdometryConfig)


def dotted_overrides(items, where: str = "--set") -> dict[str, Any]:
    """``FIELD=VALUE`` strings as ``override``'s nested dict (a dotted field nests:
    ``graph.min_fitness=0.8`` -> ``{"graph": {"min_fitness": 0.8}}``; VALUE is read as YAML)."""
    import yaml

    values: dict[str, Any] = {}
    for item in items:
        key, eq, value = item.partition("=")
        if not eq or not key:
            raise ConfigError(f"{where} {item!r}: expected FIELD=VALUE")
        *parents, leaf = key.split(".")
        node = values
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = yaml.safe_load(value)
    return values


def override(cfg: Any, values: dict[str, Any], where: str = "config") -> Any:
    """A copy of the frozen dataclass ``cfg`` with ``values`` (nested dicts) replacing its fields.

    Raises ``ConfigError`` naming the field when a key is unknown or a value has the wrong type.
    """
    if not isinstance(values, dict):
        raise ConfigError(f"{where}: expected a mapping, got {values!r}")
    changes = {}
    fields = {f.name: f for f in dataclasses.fields(cfg)}
    for key, value in values.items():
        if key not in fields:
            raise ConfigError(f"{where}.{key}: unknown field (known: {', '.join(fields)})")
        current = getattr(cfg, key)
        if dataclasses.is_dataclass(current):
            changes[key] = override(current, value, f"{where}.{key}")
        else:
            changes[key] = _coerce(current, value, f"{where}.{key}")
    return dataclasses.replace(cfg, **changes)


def _coerce(current: Any, value: Any, where: str) -> Any:
    if isinstance(current, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true/false, got {value!r}")
        return value
    if isinstance(current, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: expected an integer, got {value!r}")
        return value
    if isinstance(current, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            if value in ("inf", ".inf"):
                return math.inf
            raise ConfigError(f"{where}: expected a number, got {value!r}")
        if math.isnan(value):
            raise ConfigError(f"{where}: expected a number, got NaN")
        return float(value)
    if isinstance(current, tuple) and current and all(isinstance(c, str) for c in current):
        # a list of names (observation channels): any length, strings only
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            raise ConfigError(f"{where}: expected a list of names, got {value!r}")
        return tuple(value)
    if isinstance(current, tuple):
        if not isinstance(value, (list, tuple)) or len(value) != len(current):
            raise ConfigError(f"{where}: expected a list of {len(current)}, got {value!r}")
        return tuple(type(c)(v) for c, v in zip(current, value))
    if isinstance(current, str) and not isinstance(value, str):
        raise ConfigError(f"{where}: expected a string, got {value!r}")
    return value


def load_config(path: str | Path, base: Any | None = None, _seen: tuple[Path, ...] = (),
                skip: tuple[str, ...] = ()) -> Any:  # fmt: skip
    """Read a YAML preset and apply it to ``base`` (default ``SimConfig()``).

    A preset may name another one as ``base: other.yaml`` (relative to its own folder): that one is
    applied first, then this one's fields on top. Top-level keys in ``skip`` are read by the caller
    (``yaml_key``), not fields of ``base``.
    """
    import yaml

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: file not found")
    with path.open() as fh:
        try:
            data = yaml.safe_load(fh) or {}
        except yaml.YAMLError as e:
            raise ConfigError(f"{path}: not valid YAML ({e})") from None
    cfg = base if base is not None else SimConfig()
    if isinstance(data, dict):
        data = {k: v for k, v in data.items() if k not in skip}
    if isinstance(data, dict) and "base" in data:
        parent = path.parent / str(data.pop("base"))
        if parent.resolve() in _seen:
            raise ConfigError(f"{path}: base {parent} includes itself")
        if not parent.is_file():
            raise ConfigError(f"{path}.base: {parent}: file not found")
        cfg = load_config(parent, cfg, (*_seen, path.resolve()), skip)
    return override(cfg, data, str(path))


def yaml_key(path: str | Path, key: str, default: Any = None) -> Any:
    """The top-level ``key`` of a YAML file (``default`` when the file does not set it)."""
    import yaml

    with Path(path).open() as fh:
        data = yaml.safe_load(fh) or {}
    return data.get(key, default) if isinstance(data, dict) else default


def to_dict(cfg: Any) -> dict[str, Any]:
    """The config as plain nested dicts (for saving beside a run)."""
    return dataclasses.asdict(cfg)


@dataclass(frozen=True)
class EnvConfig:
    """Everything ``FireUGV-v0`` wires together."""

    sim: SimConfig = field(default_factory=SimConfig)
    mapping: MappingConfig = field(default_factory=MappingConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    observation: ObservationConfig = field(default_factory=ObservationConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    max_steps: int = 500
    """[steps] an episode is truncated here (the paper's limit)"""
    camera_period: int = 1
    """[steps] the cameras and the heat grid update every this many steps (LiDAR every step)"""


@dataclass(frozen=True)
class DQNConfig:
    """The Q-network and its learner (``fireugv.agent``): the paper's values by default."""

    hidden: int = 512
    """[-] units of the fully connected layer"""
    dueling: bool = False
    """value and advantage heads (Wang et al. 2016) instead of one Q head"""
    double: bool = False
    """Double DQN targets: the online net picks the next action, the target net values it"""
    n_step: int = 1
    """[steps] n-step returns (1 = the paper's one-step targets)"""
    gamma: float = 0.99
    """[-] discount"""
    lr: float = 1e-4
    """[-] Adam learning rate"""
    adam_eps: float = 1e-8
    """[-] Adam epsilon (torch's default; the paper names none)"""
    batch_size: int = 32
    """[transitions] per gradient step"""
    target_update: int = 1000
    """[env steps] the target network is copied from the online one this often"""
    grad_clip: float = 10.0
    """[-] max global gradient norm"""
    huber_delta: float = 1.0
    """[-] Huber loss: quadratic within this TD error, linear outside"""
    eps_start: float = 1.0
    """[-] exploration epsilon at step 0"""
    eps_end: float = 0.1
    """[-] ... decayed exponentially (geometrically) to this"""
    eps_steps: int = 200_000
    """[env steps] ... over this many steps, then held"""
    eval_epsilon: float = 0.0
    """[-] epsilon of the greedy policy when evaluated"""
    demo_weight: float = 0.0
    """[-] weight of the large-margin loss on demonstration transitions (Hester et al. 2018,
    DQfD): ``max_a [Q(s, a) + margin (a != a_E)] - Q(s, a_E)``; 0 = TD loss only"""
    demo_margin: float = 0.8
    """[-] the margin by which the demonstrator's action must beat every other (DQfD's 0.8)"""
    shield: bool = False
    """forward shield (``fireugv.agent.shield``): FORWARD is not allowed, in acting and in the
    learner's target, while the occupancy crop shows an obstacle in the robot's path"""
    shield_start: float = 0.26
    """[m] where the shielded path starts, ahead of the robot's centre: 0.26 = just outside its
    body (as A*'s front check); 0 also catches what its front half touches (a doorway narrower
    than the robot, whose edges sit beside it)"""
    shield_ahead: float = 0.45
    """[m] how far the shielded path reaches beyond the robot's body (0.26 m from its centre)"""
    shield_half_width: float = 0.27
    """[m] half width of the shielded path (the robot's radius 0.25 and a margin)"""
    shield_occupied_u8: int = 140
    """[0-255] crop value from which a cell blocks: above the grid's even odds (128); the crop is
    resampled from 0.1 m to 0.125 m cells, which blurs a one-cell wall below A*'s 170"""


@dataclass(frozen=True)
class ReplayConfig:
    """Experience replay (``fireugv.agent.replay``)."""

    kind: str = "per"
    """``per`` (proportional prioritized, Schaul et al. 2016) or ``uniform`` (the ablation)"""
    capacity: int = 50_000
    """[transitions] buffer size"""
    alpha: float = 0.6
    """[-] priority exponent"""
    beta0: float = 0.4
    """[-] importance-sampling exponent at the start ..."""
    beta1: float = 1.0
    """[-] ... annealed linearly to this at the end of training"""
    eps: float = 1e-6
    """[-] added to |TD error| so no transition has zero priority"""
    beta_steps: int = 0
    """[env steps] length of the beta annealing; 0 = the run's ``train.steps`` (resolved when the run
    starts and saved, so a resumed run with a longer budget keeps its schedule)"""


@dataclass(frozen=True)
class LearnerConfig:
    """How the learner runs on this CPU (speed only: the maths is the same, up to bf16's rounding)."""

    bf16: bool = True
    """``torch.autocast(device, bfloat16)`` for the forward passes, the target network stored in
    bf16, where the device computes bf16 natively (``fireugv.agent.dqn.bf16_native``: oneDNN's
    bf16 on an AVX-512 / AMX CPU, a CUDA GPU with bf16); elsewhere the learner runs in fp32. Acting
    stays fp32. On this project's AMX CPU a batch-32 update is 1.10-1.16x fp32's speed; the learning of
    a 100k-step pair of runs is in ``results/bf16_pair``"""
    channels_last: bool = False
    """NHWC memory format for the convolutions"""
    compile: bool = False
    """``torch.compile`` the Q-network"""
    threads: int = 1
    """[-] torch intra-op threads of the learner (the env workers use the other cores)"""
    device: str = "cpu"
    """where the learner's networks train: ``cpu``, ``cuda`` (``cuda:N``) or ``auto`` (CUDA when
    torch sees a GPU, else the CPU); acting stays on the CPU beside the env workers"""


@dataclass(frozen=True)
class TrainConfig:
    """The training run (``fireugv.train``)."""

    steps: int = 300_000
    """[env steps] training budget"""
    seed: int = 0
    """[-] seeds the env streams, exploration, replay sampling and the network's initialisation"""
    maps: str = "maps/train"
    """map set the agent trains on"""
    eval_maps: str = "maps/val"
    """map set of the periodic evaluation (never maps/test)"""
    spawn_near_fire: float = 0.0
    """[-] curriculum: chance that a *training* episode starts within ``spawn_near_distance`` (path
    length) of a fire instead of in a spawn zone (``sim.fire.spawn_near_fire`` of the training envs;
    evaluation always uses the map's zones)"""
    spawn_near_distance: float = 5.0
    """[m] farthest path length to the fire's edge of a near-fire training spawn"""
    camera_period: int = 2
    """[steps] the *training* envs' camera period (``EnvConfig.camera_period``; 0 = the env's own):
    rendering is about a third of an env step. At period 2 the heat grid detects the same fires on
    the same trajectories, 3.3-4.6 steps later on average (``results/camera_period``); evaluation and
    checkpoints keep ``env.camera_period``"""
    demo_fraction: float = 0.0
    """[-] chance that a training episode is driven by the A* baseline, its transitions stored in the
    replay like the agent's own (``fireugv.agent.demo``); 0 = none"""
    demo_until: int = 0
    """[env steps] demonstrations only before this step of the run (0 = the whole run)"""
    n_envs: int = 2
    """[-] envs collecting in parallel with the learner (a vector step adds one transition each)"""
    overlap: bool = True
    """the learner trains in a thread beside the collecting loop (``fireugv.learner_thread``: at
    most 4 updates behind, the same replay ratio); False: in lockstep between starting a vector
    step and collecting it, which makes a run bit-for-bit reproducible"""
    executor: str = "local"
    """where the envs run: ``local`` (worker processes on this machine, ``collectors``) or ``ray``
    (Ray actors, ``fireugv.ray_collectors``: ``actors`` of them on the cluster at ``ray_address``)"""
    actors: int = 0
    """[-] ``executor: ray``: Ray actors the envs are split over (0: one per env)"""
    ray_address: str = ""
    """``executor: ray``: the cluster's address (``HEAD:6379``; empty: a local Ray)"""
    collectors: int = 0
    """[-] worker processes the envs are split over, each stepping its envs in turn (0: one per env,
    at most one per core; a single env then steps in the main process). The split changes only the
    speed: the same seeds give the same transitions. On 2 cores with the learner thread, one
    process per env and one for both trade places from run to run (147-154 against 136-137 steps/s
    in one profile, 117-122 against 102-131 in another: ``fireugv bench agent``)"""
    learning_starts: int = 5_000
    """[env steps] random-policy warm-up before the first gradient step"""
    train_freq: int = 4
    """[env steps] one gradient step per this many env steps"""
    log_every: int = 1_000
    """[env steps] a row of train.csv"""
    eval_every: int = 25_000
    """[env steps] periodic evaluation on ``eval_maps`` (0 = never)"""
    eval_episodes: int = 6
    """[episodes] per periodic evaluation"""
    checkpoint_every: int = 10_000
    """[env steps] atomic checkpoint (model, optimizer, replay, schedules, RNG states)"""
    save_replay: bool = True
    """keep the replay buffer in the checkpoint so a resumed run continues exactly"""


@dataclass(frozen=True)
class HeuristicConfig:
    """The heuristic searcher (``fireugv.agent.heuristic``): plan on the SLAM occupancy grid toward
    the nearest fire in the heat belief, search with camera viewpoints while none is, spray in reach.

    ``search`` picks the variant: ``frontier`` (the paper's baseline: frontier exploration, the
    default) or ``viewpoint`` (camera-viewpoint search; ``heuristic_preset("viewpoint")``)."""

    search: str = "frontier"
    """``frontier``: the nearest frontier or unsearched floor cell (the paper's baseline, the
    default: on 30 maps/val episodes 63 % / 57 % against the viewpoint searcher's 40 % / 37 %,
    ``results/searcher/``); ``viewpoint``: goals are camera poses that see unsearched floor, scored
    by gain over time to reach (``fireugv.agent.heuristic``, ``heuristic_preset("viewpoint")``)"""
    plan_cell: float = 0.1
    """[m] cell of the planning grid (0.2 m closed 0.9 m doorways after inflation: measured)"""
    inflate: float = 0.25
    """[m] occupied cells grow by this (the robot radius)"""
    leaf_extent: float = 1.0
    """[m] frontier A* with ``doors`` on, where even the plan through the door leaves finds no way
    (the robot's part of the map is closed: a shut leaf seen only in part, its unseen rest and
    inflation closing the doorway): for ``SEALED_STEPS`` the door cells grow this far along the
    LiDAR's occupied cells they touch (``door_leaves``), so a leaf counts as a door along its
    whole width (1.0 m: the widest generated door is 1.05 m). 0: turn in place instead"""
    frontier_seen: bool = True
    """frontier A*: a frontier borders cells no LiDAR beam has reached (``Belief.seen``), not every
    cell the map holds unknown: a cart's wake passes through the unknown band as its log-odds go
    from occupied to free, and the robot followed a cart down its lane chasing it"""
    scan_front: bool = True
    """frontier A*: the front check also stops at the latest LiDAR scan's returns in the swept
    path (``Belief.scan``), not only at the map's occupied cells: a cart moving off ahead leaves its
    rear face on cells the log-odds still hold free, and the robot drove into it step after step"""
    exit_ring: bool = True
    """frontier A*: standing inside the inflation, the raw-free cells within ``inflate`` of the robot
    are free for its plan (a path out of it; the swept-path check still keeps it off the
    obstacle), not only those within one planning cell, which left a robot beside a door jamb
    with no path and turning in place"""
    clearance: float = 0.0
    """[m] frontier A*: planning cells closer than this to an obstacle cost more, rising from
    nothing at ``clearance`` to ``clearance_cost`` at ``inflate`` (a costmap's inflation decay), so
    paths keep to the middle of doorways and corridors (0 = off, the default: at 0.6 m, 50 maps/train
    episodes gave 62 % / 56 % and 1.18 collisions per episode against 60 % / 54 % / 0.72, 30 maps/val
    70 % / 60 % / 0.37 against 67 % / 60 % / 0.53, and with the true fires painted in 80 % / 80 %
    against 88 % / 82 % on maps/train: within noise, no default)"""
    clearance_cost: float = 2.0
    """[-] the extra cost per cell at ``inflate`` from an obstacle (``clearance``)"""
    occupied_u8: int = 170
    """[-] occupancy value from which a cell is an obstacle"""
    free_u8: int = 90
    """[-] occupancy value below which a cell is known free"""
    unknown_cost: float = 2.0
    """[-] cost multiplier of moving through unknown cells"""
    heat_threshold: int = 150
    """[-] heat value (0-255) from which a cell is taken for a fire"""
    spray_reach: float = 0.75
    """[m] spray when the fire's nearest hot cell (its near surface) is this close to the robot
    centre: the robot's edge then within 0.5 m of the fire (navigation success), the nozzle in reach"""
    fire_sight: bool = True
    """frontier A*: the fire's goal is floor within reach that a straight line joins to the fire
    through the LiDAR map, and the robot drives straight at it or sprays only with that line clear
    (off in the paper preset: the goal disc round the fire reaches across a wall, where the robot
    stands turning at the wall with the fire 1.3 m off behind it)"""
    fire_choice: str = "nearest"
    """which fire in the heat belief is the goal: ``nearest``, the peak of the hot cells nearest the
    robot, or ``hottest``, the hottest cell anywhere (the paper preset: saturated cells of two
    fires, or of a fire and a false detection, take turns at being it)"""
    spray_distance: str = "surface"
    """what ``spray_reach`` is measured to: ``surface``, the fire's hot cell nearest the robot, or
    ``hottest``, its hottest cell (the paper preset; a painted or all-round-seen fire's hottest
    cell is its middle, which its solid base keeps out of reach)"""
    spray_cone: float = math.radians(15)
    """[rad] spray only when the fire is within this bearing (else turn toward it): 15 deg keeps it
    in the mist's 30 deg half-angle through the pose estimate's heading error and from the nozzle
    0.25 m ahead of the centre the bearing is measured from (the paper preset: 30 deg, where a
    fire 0.8 m off at 29 deg in the belief was 39 deg off in truth and got no water)"""
    spray_aim: float = math.radians(15)
    """[rad] viewpoint searcher: while spraying, turn back toward the fire's centre once it is off
    by more than this (the cone is 30 deg each side of the nozzle, 0.25 m ahead of the centre this
    bearing is measured from: the fire is kept in it until it is out)"""
    spray_patience: int = 24
    """[steps] after this many SPRAY steps at one fire, take it for out (0 = never): its heat can
    outlast it where the camera cannot look at those cells again. A fire at full intensity takes
    about 14 steps under full exposure (the viewpoint preset: 40; a fire put out fades from its heat
    grid within a few frames, which ends the spraying before that)"""
    spray_forget: float = 0.6
    """[m] heat within this of a fire taken for out is no goal for the rest of the episode"""
    aim_tol: float = math.radians(25)
    """[rad] drive forward when the look-ahead point is within this bearing, else turn"""
    clear_heading: bool = True
    """frontier A*: steer by the headings whose swept path is clear. With the front blocked, turn
    the way that reaches the clear heading nearest the target's bearing in the fewest turns (not
    toward the target's side, which in a doorway can spin the robot round to the way it came); and
    while turning toward a target within ``CLEAR_AHEAD_BEARING`` of the heading, drive on where the
    next heading's swept path is blocked (the robot clears a door jamb before it turns)"""
    lookahead: float = 0.6
    """[m] look-ahead distance along the path (without ``sight``, or when no point is in sight)"""
    sight: float = 2.5
    """[m] aim at the farthest path point within this path length that a straight line reaches
    through the inflated planning grid (0 = the fixed look-ahead point)"""
    replan_every: int = 4
    """[steps] replan at least this often"""
    search_every: int = 10
    """[steps] viewpoint search: score the viewpoints again this often (the path in between)"""
    bump_memory: int = 80
    """[steps] a spot where the robot pushed without moving stays an obstacle this long"""
    commit: bool = True
    """keep an exploration goal until it is reached or stops being worth it (no zig-zag between
    two goals whose costs take turns at being the lowest)"""
    goal_reached: float = 0.4
    """[m] an exploration goal this close counts as reached"""
    search_unsearched: bool = True
    """frontier search: explore toward known-free floor the camera has not looked at, too"""
    search_min: float = 0.3
    """[m] unsearched floor narrower than this (specks, strips along walls) is not a goal"""
    search_skip: float = 0.8
    """[m] unsearched floor this close to the robot is not a goal (the camera cannot look down at
    its own wheels)"""
    view_range: float = 6.0
    """[m] viewpoint search: floor within this of the camera counts as revealed by a view (the heat
    grid takes pixels to 8 m; far floor is seen at grazing angles)"""
    view_fov: float = math.radians(80)
    """[rad] horizontal field of view a viewpoint's gain is counted over (the 64 x 48 camera's is
    86 deg at its 70 deg vertical field of view; a little less keeps its edges out)"""
    view_rays: int = 48
    """[-] rays of a viewpoint's ray cast round the full circle (7.5 deg apart)"""
    view_spacing: float = 0.4
    """[m] candidate viewpoints: known-free cells on a lattice of this spacing"""
    view_unknown: bool = True
    """unknown cells in view count as gain too (the LiDAR has not reached them: a corridor going on
    past its range, a room behind a doorway), beside known-free floor the camera has not looked at"""
    view_unknown_weight: float = 1.0
    """[-] what an unknown m^2 in view is worth against a m^2 of known floor still to search"""
    view_min_gain: float = 0.6
    """[m^2] a viewpoint that reveals less unsearched floor than this is no goal"""
    view_time0: float = 0.5
    """[s] score = gain / (time to reach and turn + this): the constant keeps a viewpoint next to
    the robot from winning on a speck (0.5 s against 2 s: 16 of 20 maps/train episodes reached a
    fire against 11, 12 put out against 9; maps/val 30 episodes: 16 / 13 against 15 / 12)"""
    speed: float = 0.8
    """[m/s] forward speed in the viewpoint's time to reach (the robot's ``max_speed``)"""
    turn_rate: float = 1.2
    """[rad/s] turn rate in the viewpoint's time to turn (the robot's ``turn_rate``)"""
    view_keep: float = 0.5
    """[-] the committed viewpoint is dropped when its score falls below this fraction of the best"""
    goal_timeout: int = 40
    """[steps] a goal whose path length has not shrunk for this long is blacklisted"""
    blacklist_steps: int = 200
    """[steps] a blacklisted goal's neighbourhood is no goal for this long"""
    blacklist_radius: float = 0.6
    """[m] ... within this of it"""
    transient_cost: float = 6.0
    """[-] cost multiplier of moving through cells seen free before and blocked now (a door that
    closed, a cart): plans may go through them and wait there (0 = off: blocked is blocked)"""
    door_wait: int = 30
    """[steps] in front of such a blocked passage, wait this long for it to open; then it counts as
    closed (blocked) for ``door_retry`` steps and the plan goes elsewhere"""
    door_retry: int = 100
    """[steps] a passage given up on is tried again after this long"""
    doors: str = "fallback"
    """frontier search and the door leaves the camera saw (``Belief.passable``): ``fallback`` plans
    through them (a shut door with unknown space beyond is a frontier, and the robot waits
    ``door_wait`` steps in front of a shut one) only where the LiDAR map alone has no way to the
    fire or to any frontier; ``always`` plans through them every time, at ``transient_cost``;
    ``off`` is the paper's baseline (``heuristic_preset("paper")``)"""
    fire_doors: bool = True
    """frontier A* with ``doors`` on: the plan to a fire in the heat belief goes through the door
    leaves every time, at ``transient_cost`` (``always`` for the fire, ``doors`` for the search):
    a fire's room whose door was shut when the LiDAR looked has a way in through it, where the
    LiDAR map alone leads round through unknown space that a wall closes"""


HEURISTIC_PRESETS: dict[str, dict[str, Any]] = {
    "default": {},
    "paper": {"doors": "off", "fire_choice": "hottest", "spray_distance": "hottest",
              "spray_cone": math.radians(30), "fire_sight": False, "clear_heading": False, "exit_ring": False,
              "scan_front": False, "frontier_seen": False},
    "fallback": {"clear_heading": False, "fire_doors": False, "exit_ring": False, "leaf_extent": 0.0,
                 "scan_front": False, "frontier_seen": False},
    "viewpoint": {"search": "viewpoint", "spray_patience": 40},
    "oracle": {"search": "viewpoint", "spray_patience": 40},
}
"""named ``HeuristicConfig`` overrides. ``default`` is the paper's baseline (A* toward the hottest
detection, frontier exploration, threshold detection and spray, steering by the clear headings,
the plan to a known fire through the door leaves, a path out of the inflation round the robot, a
leaf seen in part grown to the doorway when no plan finds a way, the front check on the latest
scan, frontiers at space no beam has reached); ``fallback`` the same without those six (doors only
where the LiDAR map has no way, the fire's plan too; a blocked front turns toward the target's
side; one planning cell round the robot freed; the leaves as seen; the front check on the map
only; a frontier at every cell the map holds unknown), kept for comparison; ``viewpoint``
the camera-viewpoint
searcher; ``oracle`` the viewpoint searcher's settings on the ground-truth belief
(``fireugv.oracle``), whose planner goes through door leaves and carts it knows will clear
(``Belief.passable``): its approach, doors and spraying are the stronger"""


def heuristic_preset(name: str) -> HeuristicConfig:
    """``HeuristicConfig`` of a named preset (``HEURISTIC_PRESETS``); ``ConfigError`` names the known."""
    if name not in HEURISTIC_PRESETS:
        raise ConfigError(f"heuristic preset {name!r}: expected one of {', '.join(HEURISTIC_PRESETS)}")
    return override(HeuristicConfig(), HEURISTIC_PRESETS[name], f"heuristic[{name}]")


@dataclass(frozen=True)
class RunConfig:
    """A training run: the env, the agent, its replay, the learner's speed options, the loop."""

    env: EnvConfig = field(default_factory=EnvConfig)
    dqn: DQNConfig = field(default_factory=DQNConfig)
    replay: ReplayConfig = field(default_factory=ReplayConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    heuristic: HeuristicConfig = field(default_factory=HeuristicConfig)
    """the heuristic searcher: the A* baseline evaluated beside the DQN, and its demonstrator"""


def from_dict(cls: type, data: dict[str, Any]) -> Any:
    """Rebuild a config saved with ``to_dict`` (unknown or mistyped fields raise ``ConfigError``)."""
    return override(cls(), data, cls.__name__)
