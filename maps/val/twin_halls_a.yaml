# twin_halls_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('twin_halls', 203); the shipped sets: python maps/generate_sets.py
name: twin_halls_a
description: Two halls (5.9 and 7.4 m wide) joined by two corridors round 2 rooms
kind: twin_halls
seed: 203
resolution: 0.05
walls:
- {center: [11.0, 0.075], size: [22.0, 0.15]}
- {center: [0.075, 8.0], size: [0.15, 15.7]}
- {center: [6.125, 0.3], size: [0.15, 0.3]}
- {center: [14.375, 0.625], size: [0.15, 0.95]}
- {center: [21.925, 8.0], size: [0.15, 15.7]}
- {center: [6.125, 1.85], size: [0.15, 1.0]}
- {center: [14.375, 2.175], size: [0.15, 0.35]}
- {center: [9.275, 2.425], size: [6.45, 0.15]}
- {center: [13.95, 2.425], size: [1.0, 0.15]}
- {center: [6.125, 8.0], size: [0.15, 11.0]}
- {center: [10.225, 8.0], size: [0.15, 11.0]}
- {center: [14.375, 8.0], size: [0.15, 11.0]}
- {center: [7.05, 13.575], size: [2.0, 0.15]}
- {center: [11.725, 13.575], size: [5.45, 0.15]}
- {center: [6.125, 13.975], size: [0.15, 0.65]}
- {center: [14.375, 13.85], size: [0.15, 0.4]}
- {center: [14.375, 15.5], size: [0.15, 0.7]}
- {center: [6.125, 15.625], size: [0.15, 0.45]}
- {center: [11.0, 15.925], size: [22.0, 0.15]}
doors:
- {center: [6.125, 0.9], yaw: 1.5708, width: 0.9, kind: hinge, mode: random, toggle_rate: 0.031}
- {center: [14.375, 1.55], yaw: -1.5708, width: 0.9, kind: slide, mode: schedule, period: 34.0, open_time: 25.0, phase: 22.0}
- {center: [6.125, 14.85], yaw: 1.5708, width: 1.1, kind: hinge, mode: schedule, period: 28.0, open_time: 20.0, phase: 22.0}
- {center: [14.375, 14.6], yaw: 1.5708, width: 1.1, kind: hinge, mode: schedule, period: 40.0, open_time: 26.0, phase: 22.0}
- {center: [8.525, 13.575], yaw: 3.1416, width: 0.95, kind: hinge, mode: schedule, period: 32.0, open_time: 17.0, phase: 23.0}
- {center: [12.975, 2.425], yaw: 3.1416, width: 0.95, kind: slide, mode: open}
carts:
- {path: [[15.65, 1.35], [20.65, 1.35], [20.65, 14.65], [15.65, 14.65]], size: [0.9, 0.55], speed: 0.52}
fire_zones:
- {center: [11.6, 11.275], size: [1.4, 1.25], intensity: [0.47, 0.75], radius: [0.2, 0.38]}
- {center: [8.875, 5.15], size: [1.35, 1.6], intensity: [0.43, 0.66], radius: [0.2, 0.36]}
- {center: [17.4, 13.0], size: [1.2, 1.5], intensity: [0.44, 0.74], radius: [0.2, 0.38]}
fire_count: [1, 1]
heat_sources:
- {center: [10.375, 9.775], size: [0.15, 0.95], temperature: 63.0, height: 0.55, kind: radiator}
spawn_zones:
- {center: [3.1, 8.0], size: [1.5, 1.5]}
smoke:
  emission: 0.8
  diffusion: 0.096
  drift: [-0.025, -0.003]
  decay: 0.027
