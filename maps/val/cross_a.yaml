# cross_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('cross', 201); the shipped sets: python maps/generate_sets.py
name: cross_a
description: Two corridors crossing in a 19 x 22 m floor, 6 rooms
kind: cross
seed: 201
resolution: 0.05
walls:
- {center: [9.5, 0.075], size: [19.0, 0.15]}
- {center: [0.075, 5.9], size: [0.15, 11.5]}
- {center: [8.825, 5.9], size: [0.15, 11.5]}
- {center: [10.575, 5.9], size: [0.15, 11.5]}
- {center: [14.675, 5.9], size: [0.15, 11.5]}
- {center: [18.925, 5.9], size: [0.15, 11.5]}
- {center: [1.875, 11.725], size: [3.75, 0.15]}
- {center: [6.875, 11.725], size: [4.05, 0.15]}
- {center: [10.725, 11.725], size: [0.45, 0.15]}
- {center: [14.075, 11.725], size: [4.35, 0.15]}
- {center: [18.125, 11.725], size: [1.75, 0.15]}
- {center: [0.075, 12.6], size: [0.15, 1.6]}
- {center: [18.925, 12.6], size: [0.15, 1.6]}
- {center: [4.45, 13.475], size: [8.9, 0.15]}
- {center: [12.95, 13.475], size: [4.9, 0.15]}
- {center: [17.65, 13.475], size: [2.7, 0.15]}
- {center: [0.075, 17.7], size: [0.15, 8.3]}
- {center: [8.825, 16.175], size: [0.15, 5.25]}
- {center: [10.575, 16.875], size: [0.15, 6.65]}
- {center: [14.375, 17.7], size: [0.15, 8.3]}
- {center: [18.925, 17.7], size: [0.15, 8.3]}
- {center: [8.825, 20.775], size: [0.15, 2.15]}
- {center: [10.575, 21.475], size: [0.15, 0.75]}
- {center: [9.5, 21.925], size: [19.0, 0.15]}
doors:
- {center: [4.3, 11.725], yaw: 3.1416, width: 1.1, kind: slide, mode: schedule, period: 16.0, open_time: 10.0, phase: 3.0}
- {center: [11.425, 11.725], yaw: 0.0, width: 0.95, kind: slide, mode: schedule, period: 28.0, open_time: 14.0, phase: 20.0}
- {center: [16.75, 11.725], yaw: 0.0, width: 1.0, kind: slide, mode: schedule, period: 20.0, open_time: 13.0, phase: 8.0}
- {center: [8.825, 19.25], yaw: 1.5708, width: 0.9, kind: slide, mode: random, toggle_rate: 0.039}
- {center: [10.575, 20.65], yaw: -1.5708, width: 0.9, kind: hinge, mode: schedule, period: 16.0, open_time: 8.0, phase: 9.0}
- {center: [15.85, 13.475], yaw: 3.1416, width: 0.9, kind: slide, mode: schedule, period: 22.0, open_time: 10.0, phase: 7.0}
carts: []
fire_zones:
- {center: [11.938, 9.45], size: [1.375, 1.3], intensity: [0.43, 0.73], radius: [0.2, 0.35]}
- {center: [17.525, 9.1], size: [1.45, 1.3], intensity: [0.39, 0.67], radius: [0.2, 0.32]}
- {center: [13.1, 15.9], size: [1.2, 1.7], intensity: [0.43, 0.65], radius: [0.2, 0.31]}
fire_count: [1, 2]
heat_sources:
- {center: [10.725, 7.225], size: [0.15, 1.25], temperature: 48.0, height: 0.75, kind: radiator}
- {center: [18.775, 15.625], size: [0.15, 1.05], temperature: 46.0, height: 0.5, kind: radiator}
spawn_zones:
- {center: [1.35, 12.6], size: [0.7, 0.7]}
smoke:
  emission: 0.83
  diffusion: 0.086
  drift: [0.023, 0.006]
  decay: 0.035
