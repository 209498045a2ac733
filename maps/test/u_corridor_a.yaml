# u_corridor_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('u_corridor', 305); the shipped sets: python maps/generate_sets.py
name: u_corridor_a
description: U-shaped corridor (21.2 m legs, 1.8 m wide), 6 rooms, 4 inside
kind: u_corridor
seed: 305
resolution: 0.05
walls:
- {center: [7.625, 0.075], size: [15.25, 0.15]}
- {center: [0.075, 10.75], size: [0.15, 21.2]}
- {center: [10.425, 2.3], size: [0.15, 4.3]}
- {center: [15.175, 6.025], size: [0.15, 11.75]}
- {center: [5.25, 2.025], size: [6.6, 0.15]}
- {center: [2.025, 4.475], size: [0.15, 4.75]}
- {center: [8.475, 3.1], size: [0.15, 2.0]}
- {center: [8.475, 6.025], size: [0.15, 1.65]}
- {center: [10.425, 8.725], size: [0.15, 6.35]}
- {center: [5.25, 6.925], size: [6.6, 0.15]}
- {center: [2.025, 7.525], size: [0.15, 1.05]}
- {center: [8.475, 7.325], size: [0.15, 0.65]}
- {center: [8.475, 10.35], size: [0.15, 3.3]}
- {center: [2.025, 10.475], size: [0.15, 3.05]}
- {center: [12.8, 11.975], size: [4.9, 0.15]}
- {center: [5.25, 12.075], size: [6.6, 0.15]}
- {center: [10.425, 15.35], size: [0.15, 6.6]}
- {center: [15.175, 16.7], size: [0.15, 9.3]}
- {center: [2.025, 12.775], size: [0.15, 1.25]}
- {center: [8.475, 14.075], size: [0.15, 3.85]}
- {center: [2.025, 15.175], size: [0.15, 1.65]}
- {center: [5.25, 16.075], size: [6.6, 0.15]}
- {center: [2.025, 18.75], size: [0.15, 5.2]}
- {center: [8.475, 16.875], size: [0.15, 1.45]}
- {center: [8.475, 19.975], size: [0.15, 2.75]}
- {center: [10.425, 20.55], size: [0.15, 1.6]}
- {center: [7.625, 21.425], size: [15.25, 0.15]}
doors:
- {center: [8.475, 4.65], yaw: 1.5708, width: 1.1, kind: hinge, mode: random, toggle_rate: 0.033}
- {center: [2.025, 8.5], yaw: -1.5708, width: 0.9, kind: hinge, mode: schedule, period: 20.0, open_time: 14.0, phase: 15.0}
- {center: [8.475, 8.175], yaw: 1.5708, width: 1.05, kind: slide, mode: schedule, period: 28.0, open_time: 18.0, phase: 2.0}
- {center: [2.025, 13.875], yaw: 1.5708, width: 0.95, kind: slide, mode: schedule, period: 24.0, open_time: 18.0, phase: 1.0}
- {center: [8.475, 18.1], yaw: 1.5708, width: 1.0, kind: slide, mode: schedule, period: 40.0, open_time: 20.0, phase: 27.0}
- {center: [10.425, 5.0], yaw: -1.5708, width: 1.1, kind: hinge, mode: schedule, period: 38.0, open_time: 24.0, phase: 13.0}
- {center: [10.425, 19.2], yaw: 1.5708, width: 1.1, kind: slide, mode: open}
carts: []
fire_zones:
- {center: [11.95, 9.475], size: [1.7, 2.15], intensity: [0.35, 0.56], radius: [0.2, 0.37]}
- {center: [11.95, 14.825], size: [1.7, 1.65], intensity: [0.49, 0.78], radius: [0.2, 0.31]}
- {center: [5.0, 4.2], size: [2.1, 2.0], intensity: [0.4, 0.59], radius: [0.2, 0.32]}
fire_count: [1, 2]
heat_sources:
- {center: [10.575, 7.6], size: [0.15, 1.0], temperature: 67.0, height: 0.75, kind: radiator}
- {center: [9.575, 21.275], size: [1.35, 0.15], temperature: 56.0, height: 0.75, kind: radiator}
spawn_zones:
- {center: [1.05, 20.15], size: [0.9, 0.9]}
smoke:
  emission: 0.7
  diffusion: 0.117
  drift: [0.031, 0.005]
  decay: 0.036
