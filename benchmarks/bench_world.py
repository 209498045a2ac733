"""Time per world step and per sensor read on one core, and how much Python adds on top of PyBullet.

    python benchmarks/bench_world.py [--maps maps/test] [--steps 500] [--json out.json]

Every PyBullet call goes through a timing proxy, so each row reports the share of its time spent
inside the simulator; ``overhead`` is total / PyBullet (1.0 would mean our Python costs nothing).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from fireugv.config import SimConfig
from fireugv.sim.bodies import new_client
from fireugv.sim.mapfile import load_map
from fireugv.sim.sensors import Lidar2D, RgbdCamera, ThermalCamera, WheelOdometry
from fireugv.sim.world import World

ROOT = Path(__file__).resolve().parents[1]


class TimedClient:
    """A ``BulletClient`` stand-in that adds the time of every call to ``self.seconds``."""

    def __init__(self):
        self._client = new_client()
        self.seconds = 0.0
        self.calls = 0

    def __getattr__(self, name):
        fn = getattr(self._client, name)
        if not callable(fn):
            return fn

        def timed(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.seconds += time.perf_counter() - t0
                self.calls += 1

        return timed


def _measure(fn, client: TimedClient, n: int) -> dict:
    client.seconds, client.calls = 0.0, 0
    t0 = time.perf_counter()
    for i in range(n):
        fn(i)
    total = time.perf_counter() - t0
    return {
        "ms": 1e3 * total / n,
        "pybullet_ms": 1e3 * client.seconds / n,
        "pybullet_calls": client.calls / n,
        "overhead": total / client.seconds if client.seconds > 0 else float("nan"),
    }


def _bench_map(spec, cfg: SimConfig, steps: int, seed: int) -> dict:
    client = TimedClient()
    world = World(spec, cfg, client=client)
    sensors = {
        "lidar": Lidar2D(cfg.lidar), "rgbd_camera": RgbdCamera(cfg.camera),
        "thermal_camera": ThermalCamera(cfg.thermal), "odometry": WheelOdometry(cfg.odometry),
    }  # fmt: skip
    world.reset(seed=seed)
    for s in sensors.values():
        s.reset(world)
    actions = np.random.default_rng(seed).choice(5, size=steps, p=[0.5, 0.2, 0.2, 0.05, 0.05])
    row = {"world_step": _measure(lambda i: world.step(int(actions[i])), client, steps)}
    for name, s in sensors.items():
        row[name] = _measure(lambda i, s=s: s.read(world), client, max(steps // 3, 10))

    def full(i):
        world.step(int(actions[i]))
        for s in sensors.values():
            s.read(world)

    world.reset(seed=seed + 1)
    for s in sensors.values():
        s.reset(world)
    row["step_all_sensors"] = _measure(full, client, steps)
    t0 = time.perf_counter()
    world.reset(seed=seed + 2)
    row["reset_ms"] = 1e3 * (time.perf_counter() - t0)
    row["bodies"] = world.num_bodies()
    row["wall_boxes"] = len(spec.walls)
    world.close()
    return row


def synthetic_floor_plan(n: int, res: float, seed: int = 0) -> np.ndarray:
    """A ROS-style (254 free, 0 wall) ``n x n`` image: a grid of rooms with doorways and clutter."""
    rng = np.random.default_rng(seed)
    img = np.full((n, n), 254, np.uint8)
    wall = max(2, int(0.15 / res))
    room = int(5.0 / res)
    door = int(1.0 / res)
    for k in range(0, n, room):
        img[k : k + wall, :] = 0
        img[:, k : k + wall] = 0
        for j in range(0, n, room):
            o = int(rng.integers(wall, max(wall + 1, room - door - wall)))
            img[k : k + wall, j + o : j + o + door] = 254
            img[j + o : j + o + door, k : k + wall] = 254
    img[:wall], img[-wall:], img[:, :wall], img[:, -wall:] = 0, 0, 0, 0
    for _ in range(n // 20):  # furniture
        r, c = rng.integers(0, n - 40, 2)
        img[r : r + int(rng.integers(5, 40)), c : c + int(rng.integers(5, 40))] = 0
    return img


def bench_ros_map(n: int, res: float, tmp: Path) -> dict:
    """Load a bare ROS map of ``n x n`` pixels and build its world: times and box count."""
    import cv2
    import yaml

    cv2.imwrite(str(tmp / f"plan_{n}.pgm"), synthetic_floor_plan(n, res))
    (tmp / f"plan_{n}.yaml").write_text(yaml.safe_dump(
        {"image": f"plan_{n}.pgm", "resolution": res, "origin": [0.0, 0.0, 0.0], "negate": 0,
         "occupied_thresh": 0.65, "free_thresh": 0.196}))  # fmt: skip
    t0 = time.perf_counter()
    spec = load_map(tmp / f"plan_{n}.yaml")
    t1 = time.perf_counter()
    world = World(spec)
    t2 = time.perf_counter()
    world.reset(seed=0)
    t3 = time.perf_counter()
    world.close()
    return {
        "pixels": f"{n}x{n}", "resolution": res, "size_m": n * res, "occupied_cells": int(spec.occupancy.sum()),
        "wall_boxes": len(spec.walls), "load_s": t1 - t0, "build_world_s": t2 - t1, "reset_s": t3 - t2,
    }  # fmt: skip


def run(
    maps: str | Path = ROOT / "maps" / "test",
    steps: int = 300,
    seed: int = 0,
    pin: bool = True,
    ros_maps: tuple = ((1000, 0.05), (3000, 0.02)),
) -> dict:
    """Benchmark every map in ``maps`` (a folder or one YAML); returns rows per map and their mean."""
    if pin and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    paths = sorted(Path(maps).glob("*.yaml")) if Path(maps).is_dir() else [Path(maps)]
    if not paths:
        raise FileNotFoundError(f"{maps}: no map files")
    cfg = SimConfig()
    rows = {}
    for path in paths:
        spec = load_map(path, cfg.robot.radius)
        rows[spec.name] = _bench_map(spec, cfg, steps, seed)
    keys = ["world_step", "lidar", "rgbd_camera", "thermal_camera", "odometry", "step_all_sensors"]
    mean = {
        k: {m: float(np.mean([r[k][m] for r in rows.values()])) for m in rows[next(iter(rows))][k]}
        for k in keys
    }
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        ros = [bench_ros_map(n, res, Path(tmp)) for n, res in ros_maps]
    return {
        "ros_maps": ros,
        "maps": str(maps), "steps": steps, "cores": 1 if pin else os.cpu_count(),
        "cpu": platform.processor() or platform.machine(), "per_map": rows, "mean": mean,
        "camera": f"{cfg.camera.width}x{cfg.camera.height}", "thermal": f"{cfg.thermal.width}x{cfg.thermal.height}",
        "lidar_beams": cfg.lidar.beams,
    }  # fmt: skip


def table(result: dict) -> str:
    lines = [
        f"maps: {result['maps']}, {result['steps']} steps, {result['cores']} core; camera {result['camera']}, "
        f"thermal {result['thermal']}, LiDAR {result['lidar_beams']} beams",
        "",
        "| part | ms per call | PyBullet ms | PyBullet calls | total / PyBullet |",
        "|---|---:|---:|---:|---:|",
    ]
    for k, m in result["mean"].items():
        lines.append(
            f"| {k} | {m['ms']:.3f} | {m['pybullet_ms']:.3f} | {m['pybullet_calls']:.1f} | {m['overhead']:.2f} |"
        )
    full = result["mean"]["step_all_sensors"]["ms"]
    lines.append("")
    lines.append(f"step with every sensor: {1e3 / full:.0f} steps/s on one core")
    if not result["ros_maps"]:
        return "\n".join(lines)
    lines += ["", "Bare ROS map_server maps (synthetic floor plans):", "",
              "| image | m/px | size | occupied cells | wall boxes | load_map s | build world s | reset s |",
              "|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for r in result["ros_maps"]:
        lines.append(f"| {r['pixels']} | {r['resolution']} | {r['size_m']:.0f} m | {r['occupied_cells']} | "
                     f"{r['wall_boxes']} | {r['load_s']:.2f} | {r['build_world_s']:.2f} | {r['reset_s']:.3f} |")  # fmt: skip
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--maps", default=str(ROOT / "maps" / "test"), help="folder of maps or one map YAML"
    )
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, help="also write the numbers here")
    ap.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    ap.add_argument("--no-ros", action="store_true", help="skip the large ROS map loads")
    args = ap.parse_args(argv)
    ros = () if args.no_ros else ((1000, 0.05), (3000, 0.02))
    result = run(args.maps, args.steps, args.seed, pin=not args.all_cores, ros_maps=ros)
    print(table(result))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
