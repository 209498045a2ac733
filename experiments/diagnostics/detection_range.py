"""How far off the camera detects a fire: the heat a fire reaches in the belief against its distance.

    python experiments/diagnostics/detection_range.py [--intensity 0.45] [--radius 0.2] [--seeds 2]

In a closed corridor (smoke off) with the robot spawned ``d`` metres from one fire, the robot turns
to face it and then idles; prints the largest heat-grid value (uint8, the searcher's
``heat_threshold`` is 150) within 0.5 m of the fire over 25 camera frames, per distance and
seed: how far off a fire the camera looks at is detected at all (the heat grid's ``searched``
floor counts everything within ``PerceptionConfig.max_range``, 8 m).
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path

import numpy as np
import yaml

from fireugv.env import FireUGVEnv
from fireugv.geometry import wrap_angle
from fireugv.oracle import world_to_map
from fireugv.types import Action


def corridor(d: float, intensity: float, radius: float) -> dict:
    n = d + 3.0
    return {
        "name": f"range_{d:g}",
        "walls": [{"from": [0, 0], "to": [n, 0]}, {"from": [n, 0], "to": [n, 3]},
                  {"from": [n, 3], "to": [0, 3]}, {"from": [0, 3], "to": [0, 0]}],  # fmt: skip
        "spawn_zones": [{"center": [1.5, 1.5], "size": [0.1, 0.1]}],
        "fire_zones": [{"center": [1.5 + d, 1.5], "size": [0.1, 0.1], "intensity": [intensity, intensity],
                        "radius": [radius, radius]}],  # fmt: skip
        "fire_count": [1, 1],
        "smoke": {"emission": 0.0},
    }


def peak_heat(env: FireUGVEnv, seed: int, frames: int = 25) -> int:
    env.reset(seed=seed)
    fire = world_to_map(env).transform(env.truth.fires.position)[0]
    peak, idle = 0, 0
    while idle < frames:
        pose = env.belief().pose
        bearing = wrap_angle(math.atan2(fire[1] - pose.y, fire[0] - pose.x) - pose.yaw)
        a = Action.IDLE if abs(bearing) < 0.2 else (Action.TURN_LEFT if bearing > 0 else Action.TURN_RIGHT)
        idle += a == Action.IDLE
        env.step(int(a))
        b = env.belief()
        (r, c), _ = b.spec.world_to_cell(np.array(fire))
        n = int(round(0.5 / b.spec.resolution))
        peak = max(peak, int(b.heat[max(r - n, 0) : r + n + 1, max(c - n, 0) : c + n + 1].max()))
    return peak


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--intensity", type=float, default=0.45)
    ap.add_argument("--radius", type=float, default=0.2)
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--distances", type=float, nargs="+", default=[3, 4, 5, 6, 6.5, 7, 7.5])
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    for d in args.distances:
        path = tmp / f"range_{d:g}.yaml"
        path.write_text(yaml.safe_dump(corridor(d, args.intensity, args.radius)))
        env = FireUGVEnv(maps=str(path))
        peaks = [peak_heat(env, s) for s in range(args.seeds)]
        env.close()
        print(f"{d:4.1f} m from the fire's centre: peak heat {peaks}", flush=True)


if __name__ == "__main__":
    main()
