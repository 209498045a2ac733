"""The PyBullet world: collisions, doors, carts, fires, spray, determinism, resets."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import corridor, make_map

from fireugv.config import SimConfig
from fireugv.geometry import Pose2
from fireugv.sim.world import World
from fireugv.types import Action

INNER_X = 9.925  # inner face of the corridor's end wall
R = SimConfig().robot.radius


@pytest.fixture
def world():
    w = World(make_map(corridor()))
    w.reset(seed=0)
    yield w
    w.close()


def drive(world, action, n):
    return [world.step(action) for _ in range(n)]


def test_robot_stops_at_wall_and_counts_contact(world):
    world.place_robot(Pose2(8.5, 1.5, 0.0))
    world.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    steps = drive(world, Action.FORWARD, 20)
    x = steps[-1].robot_pose.x
    assert x <= INNER_X - R + 1e-3, "never passes through the wall"
    assert x > INNER_X - R - 0.03, "stops at the wall, not short of it"
    hits = [s for s in steps if s.collided]
    assert hits and all(s.collision_with == "wall" for s in hits)
    assert not steps[0].collided
    # turning in place against the wall is not a collision
    assert not any(s.collided for s in drive(world, Action.TURN_LEFT, 3))


def test_robot_stops_at_closed_door():
    walls = corridor()["walls"] + [
        {"from": [5, 0], "to": [5, 1.0]},
        {"from": [5, 2.0], "to": [5, 3]},
    ]
    door = {"center": [5, 1.5], "yaw": math.pi / 2, "width": 1.0, "mode": "closed"}
    data = corridor(walls=walls, doors=[door], fire_zones=[{"center": [2.5, 1.5], "size": [1, 1]}])
    data["spawn_zones"] = [{"center": [1.0, 1.5], "size": [0.5, 0.5]}]
    w = World(make_map(data))
    w.reset(seed=0)
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    w.place_robot(Pose2(3.5, 1.5, 0.0))
    steps = drive(w, Action.FORWARD, 15)
    assert steps[-1].robot_pose.x < 5.0 - 0.03 - R + 1e-3
    assert any(s.collision_with == "door" for s in steps)
    w.close()


def test_robot_stops_at_cart_and_cart_waits_for_robot():
    data = corridor(carts=[{"path": [[6.0, 1.5], [6.0001, 1.5]], "size": [0.8, 0.6], "speed": 0.0}])
    w = World(make_map(data))
    w.reset(seed=0)
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    w.carts[0].s = 0.0
    w.carts[0]._place(0.0)
    w.place_robot(Pose2(4.0, 1.5, 0.0))
    steps = drive(w, Action.FORWARD, 15)
    assert steps[-1].robot_pose.x < 6.0 - 0.4 - R + 1e-3
    assert any(s.collision_with == "cart" for s in steps)
    w.close()
    # a moving cart heading for a robot at rest stops short of it: the robot is not hit
    data = corridor(carts=[{"path": [[2.0, 1.5], [8.0, 1.5]], "size": [0.8, 0.6], "speed": 1.0}])
    w = World(make_map(data))
    w.reset(seed=0)
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    w.carts[0].s = 0.0
    w.carts[0]._place(0.0)
    w.place_robot(Pose2(5.0, 1.5, math.pi / 2))
    steps = drive(w, Action.IDLE, 20)
    assert not any(s.collided for s in steps)
    assert w.carts[0].blocked
    gap = (5.0 - R) - (steps[-1].cart_poses[0, 0] + 0.4)
    clearance, step = SimConfig().carts.clearance, 1.0 * SimConfig().physics.control_dt
    assert clearance <= gap <= clearance + step + 1e-6, "waits just short of the robot"
    w.close()


def test_spray_in_range_lowers_fire_out_of_range_does_not(world):
    world.set_fires(np.array([[6.0, 1.5]]), np.array([0.3]), np.array([0.6]))
    world.place_robot(Pose2(6.0 - 0.3 - R - 1.0, 1.5, 0.0))  # 1.0 m from the fire's edge, facing it
    drive(world, Action.SPRAY, 4)
    assert world.truth().fires.intensity[0] < 0.6 - 0.2
    assert world.truth().water_used > 0
    # the same fire seen from 2.5 m does not drop: it grows
    world.set_fires(np.array([[6.0, 1.5]]), np.array([0.3]), np.array([0.6]))
    world.place_robot(Pose2(6.0 - 0.3 - R - 2.5, 1.5, 0.0))
    drive(world, Action.SPRAY, 4)
    assert world.truth().fires.intensity[0] > 0.6
    # in range but facing away: no effect either
    world.set_fires(np.array([[6.0, 1.5]]), np.array([0.3]), np.array([0.6]))
    world.place_robot(Pose2(6.0 - 0.3 - R - 1.0, 1.5, math.pi))
    drive(world, Action.SPRAY, 4)
    assert world.truth().fires.intensity[0] > 0.6


def test_sustained_spray_extinguishes(world):
    world.set_fires(np.array([[6.0, 1.5]]), np.array([0.3]), np.array([0.5]))
    world.place_robot(Pose2(5.0, 1.5, 0.0))
    steps = drive(world, Action.SPRAY, 20)
    out = [s.step for s in steps if s.extinguished]
    assert len(out) == 1
    after = [s for s in steps if s.step >= out[0]]
    assert not after[0].fires.burning[0] and after[0].fires.n_burning == 0
    below = [s for s in steps if s.fires.intensity[0] < SimConfig().fire.extinguish_threshold]
    assert out[0] - below[0].step >= SimConfig().fire.sustain_steps - 1, "sustained drop, not a dip"


def test_unattended_fire_grows(world):
    world.set_fires(np.array([[8.0, 1.5]]), np.array([0.3]), np.array([0.4]))
    world.place_robot(Pose2(1.5, 1.5, 0.0))
    seq = [s.fires.intensity[0] for s in drive(world, Action.IDLE, 40)]
    assert all(b > a for a, b in zip(seq, seq[1:]))
    assert seq[-1] > 0.45


def test_spray_blocked_by_wall():
    walls = corridor()["walls"] + [{"from": [5, 0.8], "to": [5, 2.2]}]
    data = corridor(walls=walls)
    w = World(make_map(data))
    w.reset(seed=0)
    w.set_fires(np.array([[5.7, 1.5]]), np.array([0.3]), np.array([0.6]))
    w.place_robot(Pose2(4.6, 1.5, 0.0))
    drive(w, Action.SPRAY, 4)
    assert w.truth().fires.intensity[0] > 0.6, "no water through a wall"
    w.close()


def test_door_follows_schedule():
    walls = corridor()["walls"] + [
        {"from": [5, 0], "to": [5, 1.0]},
        {"from": [5, 2.0], "to": [5, 3]},
    ]
    door = {"center": [5, 1.5], "yaw": math.pi / 2, "width": 1.0, "period": 8.0, "open_time": 4.0}
    w = World(make_map(corridor(walls=walls, doors=[door])))
    w.reset(seed=0)
    w.place_robot(Pose2(1.5, 1.5, 0.0))
    states = [s.doors_open[0] for s in drive(w, Action.IDLE, 64)]  # 16 s at 0.25 s
    dt, move = SimConfig().physics.control_dt, SimConfig().doors.move_time
    t = lambda i: (i + 1) * dt  # noqa: E731
    assert states[0] == 1.0  # open at t in [0, 4)
    i_close = next(i for i, s in enumerate(states) if t(i) >= 4.0 + move)
    assert states[i_close] == 0.0, "closed move_time after the schedule says close"
    assert 0.0 < states[int(4.0 / dt)] < 1.0, "moving, not jumping"
    i_open = next(i for i, s in enumerate(states) if t(i) >= 8.0 + move)
    assert states[i_open] == 1.0
    # the leaf's body really moved with the state
    x, y, _ = w.doors[0].leaf_pose(states[-1])
    pos, _ = w.client.getBasePositionAndOrientation(w.doors[0].body)
    assert pos[:2] == pytest.approx((x, y))
    w.close()


def test_random_doors_change():
    walls = corridor()["walls"] + [
        {"from": [5, 0], "to": [5, 1.0]},
        {"from": [5, 2.0], "to": [5, 3]},
    ]
    door = {
        "center": [5, 1.5],
        "yaw": math.pi / 2,
        "width": 1.0,
        "mode": "random",
        "toggle_rate": 0.5,
    }
    w = World(make_map(corridor(walls=walls, doors=[door])))
    w.reset(seed=3)
    w.place_robot(Pose2(1.5, 1.5, 0.0))
    states = {s.doors_open[0] for s in drive(w, Action.IDLE, 100)}
    assert 0.0 in states and 1.0 in states
    w.close()


def test_reset_reseeds_fires_from_zones():
    m = make_map(corridor(fire_count=[1, 3]))
    w = World(m)
    seen = []
    for seed in range(8):
        t = w.reset(seed=seed)
        f = t.fires
        assert 1 <= len(f.radius) <= 3
        assert ((f.position[:, 0] >= 7.4) & (f.position[:, 0] <= 8.6)).all()
        assert ((f.intensity >= 0.4) & (f.intensity <= 0.7)).all()
        assert f.burning.all()
        seen.append(tuple(f.position[0]))
        d = math.hypot(*(f.position[0] - t.robot_pose.as_array()[:2]))
        assert d > 2.0
    assert len(set(seen)) == 8
    assert w.reset(seed=5).fires.position.tolist() == w.reset(seed=5).fires.position.tolist()
    w.close()


def test_same_seed_same_episode_bit_for_bit():
    from fireugv.sim.sensors import Lidar2D, RgbdCamera, ThermalCamera, WheelOdometry

    data = corridor(
        carts=[
            {
                "path": [[3.0, 1.0], [7.0, 1.0], [7.0, 2.0], [3.0, 2.0]],
                "size": [0.6, 0.4],
                "speed": 0.5,
            }
        ],
        smoke={"emission": 1.0, "drift": [0.1, 0.0]},
    )
    m = make_map(data)
    cfg = SimConfig()

    def episode():
        w = World(m, cfg)
        w.reset(seed=11)
        sensors = [
            Lidar2D(cfg.lidar),
            RgbdCamera(cfg.camera),
            ThermalCamera(cfg.thermal),
            WheelOdometry(cfg.odometry),
        ]
        for s in sensors:
            s.reset(w)
        actions = np.random.default_rng(0).integers(0, 5, 60)
        out = []
        for a in actions:
            t = w.step(int(a))
            lidar, cam, th, od = (s.read(w) for s in sensors)
            out.append((t.robot_pose.as_array(), t.fires.intensity, t.cart_poses, w.smoke.density.copy(),
                        lidar.ranges_m, cam.rgb, cam.depth_m, th.temperature_c, od.pose.as_array()))  # fmt: skip
        w.close()
        return out

    a, b = episode(), episode()
    for sa, sb in zip(a, b):
        for xa, xb in zip(sa, sb):
            np.testing.assert_array_equal(xa, xb)


def test_thousand_resets_do_not_leak():
    psutil = pytest.importorskip("psutil")
    m = make_map(
        corridor(fire_count=[1, 3], carts=[{"path": [[3.0, 1.5], [7.0, 1.5]], "size": [0.6, 0.4]}])
    )
    w = World(m)
    w.reset(seed=0)
    for _ in range(50):
        w.reset()
        w.step(Action.SPRAY)
    static = w.num_bodies() - len(w.truth().fires.radius)
    rss = psutil.Process().memory_info().rss
    counts = set()
    for _ in range(1000):
        t = w.reset()
        w.step(Action.FORWARD)
        counts.add(w.num_bodies() - len(t.fires.radius))
    grown = psutil.Process().memory_info().rss - rss
    assert counts == {static}, "bodies other than this episode's fires never change"
    assert grown < 20 * 2**20, f"memory grew {grown / 2**20:.1f} MB over 1000 resets"
    w.close()


def test_ground_truth_is_separate_and_true_occupancy_has_actors():
    data = corridor(carts=[{"path": [[3.0, 1.5], [3.0001, 1.5]], "size": [0.8, 0.6], "speed": 0.0}])
    w = World(make_map(data))
    t = w.reset(seed=0)
    occ = w.true_occupancy()
    (r, c), _ = w.spec.grid.world_to_cell(np.array(w.carts[0].pose_at(w.carts[0].s)[:2]))
    assert occ[r, c] and not w.spec.occupancy[r, c]
    (r, c), _ = w.spec.grid.world_to_cell(t.fires.position[0])
    assert occ[r, c]
    assert dataclasses.is_dataclass(t) and t.step == 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        t.step = 3
    w.close()


def test_every_wall_box_is_solid_beyond_pybullets_compound_limit():
    """PyBullet keeps only 16 children per shape array: a map of 60 boxes must still have 60 solid ones."""
    pillars = [{"center": [0.6 + 0.15 * i, 2.5], "size": [0.08, 0.3]} for i in range(60)]
    w = World(make_map(corridor(walls=corridor()["walls"] + pillars)))
    w.reset(seed=0)
    assert len(w.spec.walls) == 64
    starts = [(p["center"][0], p["center"][1], 3.0) for p in pillars]
    ends = [(p["center"][0], p["center"][1], 0.5) for p in pillars]
    hits = w.client.rayTestBatch(starts, ends)
    assert all(h[0] in w.wall_bodies for h in hits)
    w.close()


def _with(cfg: SimConfig, **parts) -> SimConfig:
    r = dataclasses.replace
    return r(cfg, **{k: r(getattr(cfg, k), **v) for k, v in parts.items()})


def test_near_fire_spawns_lie_within_the_path_length_asked_for():
    """The curriculum's spawns: path length to a fire's edge in [min, near], every fire's edge at least
    min away in a straight line, off door swings; a map's zones otherwise (p = 0 leaves them as they are)."""
    from fireugv.geodesic import GeodesicDistance
    from fireugv.sim.mapfile import load_map

    base = SimConfig()
    spec = load_map("maps/train/rooms_a.yaml", base.robot.radius)
    zones = World(spec, _with(base, fire={"spawn_near_fire": 0.0}))
    plain = World(spec)
    near = World(spec, _with(base, fire={"spawn_near_fire": 1.0, "spawn_near_distance": 4.0}))
    paths = GeodesicDistance(near.static_occupancy(), spec.grid, base.robot.radius)
    mn, far_from_zone = base.fire.min_spawn_distance, 0
    for seed in range(12):
        z, p, t = zones.reset(seed=seed), plain.reset(seed=seed), near.reset(seed=seed)
        assert z.robot_pose == p.robot_pose  # p = 0 changes nothing
        x, y = t.robot_pose.x, t.robot_pose.y
        f = t.fires
        edge = np.hypot(*(f.position - [x, y]).T) - f.radius
        assert edge.min() >= mn - 1e-6
        path = min(paths.distance(x, y, *q) - r for q, r in zip(f.position, f.radius))
        assert path <= 4.0 + 0.15, f"seed {seed}: {path:.2f} m along the path"
        for d in near.doors:  # never in a door's swing
            assert math.hypot(x - d.spec.cx, y - d.spec.cy) > d.spec.width * 0.5
        far_from_zone += not any(
            abs(x - s.cx) <= s.w / 2 and abs(y - s.cy) <= s.h / 2 for s in spec.spawn_zones
        )
    assert far_from_zone >= 10  # they are not the zones' spawns
    for w in (zones, plain, near):
        w.close()


def test_more_carts_share_a_loop_evenly_and_never_close_up():
    data = corridor(carts=[{"path": [[2.0, 0.8], [8.0, 0.8], [8.0, 2.2], [2.0, 2.2]], "size": [0.6, 0.4],
                            "speed": 1.0}])  # fmt: skip
    w = World(make_map(data), _with(SimConfig(), carts={"per_loop": 3}))
    w.reset(seed=0)
    w.set_fires(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    assert len(w.carts) == 3
    length = w.carts[0].loop_length
    s = sorted(k.s for k in w.carts)
    assert np.allclose(np.diff(s + [s[0] + length]), length / 3)
    w.place_robot(Pose2(5.0, 1.2, 0.0))  # beside the lower leg: the lead cart waits there
    least, waited = np.inf, set()
    for _ in range(120):
        w.step(Action.IDLE)
        for i, k in enumerate(w.carts):
            least = min(least, (k.ahead.s - k.s) % length)
            if k.blocked:
                waited.add(i)
    assert len(waited) >= 2, "the robot held one cart up and the one behind it waited in turn"
    assert least >= 0.6 + 0.5 - 1e-6
    w.close()
