# rooms_b: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('rooms', 104); the shipped sets: python maps/generate_sets.py
name: rooms_b
description: 3 x 2 rooms (17.2 x 9.6 m) joined by doors along a tree
kind: rooms
seed: 104
resolution: 0.05
walls:
- {center: [8.75, 0.075], size: [17.5, 0.15]}
- {center: [0.075, 2.5], size: [0.15, 4.7]}
- {center: [5.775, 1.575], size: [0.15, 2.85]}
- {center: [11.175, 2.5], size: [0.15, 4.7]}
- {center: [17.425, 2.5], size: [0.15, 4.7]}
- {center: [5.775, 4.4], size: [0.15, 0.9]}
- {center: [1.925, 4.925], size: [3.85, 0.15]}
- {center: [9.05, 4.925], size: [8.5, 0.15]}
- {center: [15.9, 4.925], size: [3.2, 0.15]}
- {center: [0.075, 7.375], size: [0.15, 4.75]}
- {center: [5.775, 5.675], size: [0.15, 1.35]}
- {center: [11.175, 6.2], size: [0.15, 2.4]}
- {center: [17.425, 7.375], size: [0.15, 4.75]}
- {center: [5.775, 8.6], size: [0.15, 2.3]}
- {center: [11.175, 9.025], size: [0.15, 1.45]}
- {center: [8.75, 9.825], size: [17.5, 0.15]}
doors:
- {center: [4.325, 4.925], yaw: 3.1416, width: 0.95, kind: slide, mode: schedule, period: 38.0, open_time: 23.0, phase: 36.0}
- {center: [5.775, 3.475], yaw: -1.5708, width: 0.95, kind: hinge, mode: random, toggle_rate: 0.053}
- {center: [5.775, 6.9], yaw: 1.5708, width: 1.1, kind: slide, mode: random, toggle_rate: 0.035}
- {center: [11.175, 7.85], yaw: 1.5708, width: 0.9, kind: hinge, mode: schedule, period: 34.0, open_time: 21.0, phase: 0.0}
- {center: [13.8, 4.925], yaw: 3.1416, width: 1.0, kind: hinge, mode: schedule, period: 28.0, open_time: 16.0, phase: 7.0}
carts: []
fire_zones:
- {center: [13.925, 2.0], size: [2.35, 1.8], intensity: [0.32, 0.72], radius: [0.2, 0.35]}
fire_count: [1, 3]
heat_sources:
- {center: [14.925, 0.225], size: [1.15, 0.15], temperature: 62.0, height: 0.55, kind: radiator}
spawn_zones:
- {center: [1.65, 1.65], size: [1.5, 1.5]}
smoke:
  emission: 0.86
  diffusion: 0.107
  drift: [-0.022, 0.027]
  decay: 0.025
