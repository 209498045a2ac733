# office_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('office', 303); the shipped sets: python maps/generate_sets.py
name: office_a
description: 'Office floor: 21.7 m corridor, 9 offices on both sides, 2 connecting doors'
kind: office
seed: 303
resolution: 0.05
walls:
- {center: [11.0, 0.075], size: [22.0, 0.15]}
- {center: [0.075, 2.5], size: [0.15, 4.7]}
- {center: [5.125, 2.5], size: [0.15, 4.7]}
- {center: [11.675, 0.875], size: [0.15, 1.45]}
- {center: [16.275, 2.5], size: [0.15, 4.7]}
- {center: [21.925, 2.5], size: [0.15, 4.7]}
- {center: [11.675, 3.775], size: [0.15, 2.15]}
- {center: [1.65, 4.925], size: [3.3, 0.15]}
- {center: [5.825, 4.925], size: [2.95, 0.15]}
- {center: [10.8, 4.925], size: [4.8, 0.15]}
- {center: [16.4, 4.925], size: [4.6, 0.15]}
- {center: [20.825, 4.925], size: [2.35, 0.15]}
- {center: [0.075, 5.85], size: [0.15, 1.7]}
- {center: [21.925, 5.85], size: [0.15, 1.7]}
- {center: [0.425, 6.775], size: [0.85, 0.15]}
- {center: [3.925, 6.775], size: [4.35, 0.15]}
- {center: [8.925, 6.775], size: [3.75, 0.15]}
- {center: [13.75, 6.775], size: [4.0, 0.15]}
- {center: [18.0, 6.775], size: [2.4, 0.15]}
- {center: [21.15, 6.775], size: [1.7, 0.15]}
- {center: [0.075, 8.85], size: [0.15, 4.0]}
- {center: [5.475, 8.85], size: [0.15, 4.0]}
- {center: [9.425, 8.85], size: [0.15, 4.0]}
- {center: [13.575, 8.075], size: [0.15, 2.45]}
- {center: [17.825, 8.85], size: [0.15, 4.0]}
- {center: [21.925, 8.85], size: [0.15, 4.0]}
- {center: [13.575, 10.525], size: [0.15, 0.65]}
- {center: [11.0, 10.925], size: [22.0, 0.15]}
doors:
- {center: [3.825, 4.925], yaw: 3.1416, width: 1.05, kind: slide, mode: schedule, period: 36.0, open_time: 25.0, phase: 26.0}
- {center: [7.85, 4.925], yaw: 3.1416, width: 1.1, kind: hinge, mode: schedule, period: 28.0, open_time: 14.0, phase: 4.0}
- {center: [13.65, 4.925], yaw: 3.1416, width: 0.9, kind: hinge, mode: schedule, period: 16.0, open_time: 9.0, phase: 2.0}
- {center: [19.175, 4.925], yaw: 3.1416, width: 0.95, kind: hinge, mode: schedule, period: 24.0, open_time: 17.0, phase: 20.0}
- {center: [1.3, 6.775], yaw: 0.0, width: 0.9, kind: slide, mode: random, toggle_rate: 0.036}
- {center: [6.575, 6.775], yaw: 0.0, width: 0.95, kind: hinge, mode: schedule, period: 30.0, open_time: 22.0, phase: 16.0}
- {center: [11.275, 6.775], yaw: 3.1416, width: 0.95, kind: slide, mode: schedule, period: 36.0, open_time: 25.0, phase: 20.0}
- {center: [16.275, 6.775], yaw: 3.1416, width: 1.05, kind: slide, mode: schedule, period: 38.0, open_time: 20.0, phase: 13.0}
- {center: [19.75, 6.775], yaw: 0.0, width: 1.1, kind: hinge, mode: schedule, period: 30.0, open_time: 22.0, phase: 2.0}
- {center: [11.675, 2.15], yaw: -1.5708, width: 1.1, kind: slide, mode: schedule, period: 22.0, open_time: 13.0, phase: 5.0}
- {center: [13.575, 9.75], yaw: -1.5708, width: 0.9, kind: slide, mode: schedule, period: 38.0, open_time: 25.0, phase: 15.0}
carts: []
fire_zones:
- {center: [11.1, 9.3], size: [2.0, 1.8], intensity: [0.4, 0.58], radius: [0.2, 0.38]}
- {center: [18.775, 2.075], size: [1.85, 2.05], intensity: [0.38, 0.77], radius: [0.2, 0.36]}
- {center: [14.625, 2.175], size: [1.55, 1.75], intensity: [0.33, 0.63], radius: [0.2, 0.38]}
fire_count: [1, 1]
heat_sources:
- {center: [9.575, 7.65], size: [0.15, 0.8], temperature: 74.0, height: 0.65, kind: radiator}
spawn_zones:
- {center: [1.35, 5.85], size: [0.8, 0.8]}
smoke:
  emission: 0.74
  diffusion: 0.088
  drift: [-0.006, -0.022]
  decay: 0.029
