# rooms_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('rooms', 103); the shipped sets: python maps/generate_sets.py
name: rooms_a
description: 3 x 2 rooms (14.3 x 8.6 m) joined by doors along a tree
kind: rooms
seed: 103
resolution: 0.05
walls:
- {center: [7.3, 0.075], size: [14.6, 0.15]}
- {center: [0.075, 2.125], size: [0.15, 3.95]}
- {center: [4.875, 1.025], size: [0.15, 1.75]}
- {center: [9.675, 1.025], size: [0.15, 1.75]}
- {center: [14.525, 2.125], size: [0.15, 3.95]}
- {center: [9.675, 3.45], size: [0.15, 1.3]}
- {center: [4.875, 3.5], size: [0.15, 1.2]}
- {center: [2.775, 4.175], size: [5.55, 0.15]}
- {center: [8.3, 4.175], size: [3.7, 0.15]}
- {center: [12.9, 4.175], size: [3.4, 0.15]}
- {center: [0.075, 6.5], size: [0.15, 4.5]}
- {center: [4.875, 5.35], size: [0.15, 2.2]}
- {center: [9.675, 6.5], size: [0.15, 4.5]}
- {center: [14.525, 6.5], size: [0.15, 4.5]}
- {center: [4.875, 8.125], size: [0.15, 1.25]}
- {center: [7.3, 8.825], size: [14.6, 0.15]}
doors:
- {center: [4.875, 2.4], yaw: 1.5708, width: 1.0, kind: slide, mode: schedule, period: 24.0, open_time: 14.0, phase: 0.0}
- {center: [9.675, 2.35], yaw: 1.5708, width: 0.9, kind: hinge, mode: schedule, period: 38.0, open_time: 24.0, phase: 0.0}
- {center: [6.0, 4.175], yaw: 3.1416, width: 0.9, kind: hinge, mode: schedule, period: 22.0, open_time: 14.0, phase: 7.0}
- {center: [4.875, 6.975], yaw: -1.5708, width: 1.05, kind: hinge, mode: schedule, period: 38.0, open_time: 27.0, phase: 10.0}
- {center: [10.675, 4.175], yaw: 0.0, width: 1.05, kind: slide, mode: open}
carts: []
fire_zones:
- {center: [12.75, 1.725], size: [1.4, 1.95], intensity: [0.44, 0.66], radius: [0.2, 0.38]}
fire_count: [1, 2]
heat_sources:
- {center: [11.1, 0.225], size: [1.0, 0.15], temperature: 75.0, height: 0.5, kind: radiator}
- {center: [4.175, 4.025], size: [1.05, 0.15], temperature: 65.0, height: 0.7, kind: radiator}
spawn_zones:
- {center: [1.65, 1.65], size: [1.5, 1.5]}
smoke:
  emission: 0.53
  diffusion: 0.097
  drift: [0.017, 0.01]
  decay: 0.017
