# hall_b: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('hall', 108); the shipped sets: python maps/generate_sets.py
name: hall_b
description: Open 14 x 14.3 m hall, 3 side rooms along its north wall
kind: hall
seed: 108
resolution: 0.05
walls:
- {center: [7.15, 0.075], size: [14.3, 0.15]}
- {center: [0.075, 7.3], size: [0.15, 14.3]}
- {center: [14.225, 7.3], size: [0.15, 14.3]}
- {center: [1.075, 14.525], size: [2.15, 0.15]}
- {center: [4.925, 14.525], size: [3.75, 0.15]}
- {center: [8.675, 14.525], size: [1.95, 0.15]}
- {center: [12.5, 14.525], size: [3.6, 0.15]}
- {center: [0.075, 16.5], size: [0.15, 3.8]}
- {center: [4.725, 16.5], size: [0.15, 3.8]}
- {center: [8.925, 16.5], size: [0.15, 3.8]}
- {center: [14.225, 16.5], size: [0.15, 3.8]}
- {center: [7.15, 18.475], size: [14.3, 0.15]}
doors:
- {center: [2.6, 14.525], yaw: 0.0, width: 0.9, kind: hinge, mode: schedule, period: 16.0, open_time: 11.0, phase: 11.0}
- {center: [7.25, 14.525], yaw: 0.0, width: 0.9, kind: hinge, mode: schedule, period: 24.0, open_time: 17.0, phase: 2.0}
- {center: [10.175, 14.525], yaw: 0.0, width: 1.05, kind: hinge, mode: random, toggle_rate: 0.046}
carts:
- {path: [[7.15, 1.35], [12.95, 1.35], [12.95, 13.25], [7.15, 13.25]], size: [0.9, 0.55], speed: 0.36}
fire_zones:
- {center: [11.325, 16.825], size: [2.25, 1.65], intensity: [0.39, 0.65], radius: [0.2, 0.36]}
- {center: [11.3, 3.0], size: [1.5, 1.5], intensity: [0.36, 0.65], radius: [0.2, 0.37]}
fire_count: [1, 2]
heat_sources:
- {center: [10.05, 18.325], size: [1.0, 0.15], temperature: 78.0, height: 0.6, kind: radiator}
- {center: [4.575, 17.375], size: [0.15, 1.25], temperature: 64.0, height: 0.9, kind: radiator}
- {center: [0.225, 16.35], size: [0.15, 1.1], temperature: 51.0, height: 0.5, kind: radiator}
spawn_zones:
- {center: [1.65, 7.3], size: [1.5, 1.5]}
smoke:
  emission: 0.87
  diffusion: 0.062
  drift: [-0.027, 0.004]
  decay: 0.016
