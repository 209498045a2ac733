# hall_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('hall', 107); the shipped sets: python maps/generate_sets.py
name: hall_a
description: Open 15 x 13.3 m hall, 6 pillars, 3 side rooms along its north wall
kind: hall
seed: 107
resolution: 0.05
walls:
- {center: [7.65, 0.075], size: [15.3, 0.15]}
- {center: [0.075, 6.8], size: [0.15, 13.3]}
- {center: [15.225, 6.8], size: [0.15, 13.3]}
- {center: [0.85, 13.525], size: [1.7, 0.15]}
- {center: [4.5, 13.525], size: [3.6, 0.15]}
- {center: [8.925, 13.525], size: [3.25, 0.15]}
- {center: [13.475, 13.525], size: [3.65, 0.15]}
- {center: [0.075, 15.45], size: [0.15, 3.7]}
- {center: [5.525, 15.45], size: [0.15, 3.7]}
- {center: [9.875, 15.45], size: [0.15, 3.7]}
- {center: [15.225, 15.45], size: [0.15, 3.7]}
- {center: [7.65, 17.375], size: [15.3, 0.15]}
- {center: [2.65, 2.65], size: [0.5, 0.5]}
- {center: [2.65, 8.65], size: [0.5, 0.5]}
- {center: [6.85, 2.65], size: [0.5, 0.5]}
- {center: [6.85, 8.65], size: [0.5, 0.5]}
- {center: [11.05, 2.65], size: [0.5, 0.5]}
- {center: [11.05, 8.65], size: [0.5, 0.5]}
doors:
- {center: [2.2, 13.525], yaw: 0.0, width: 1.0, kind: hinge, mode: open}
- {center: [6.8, 13.525], yaw: 0.0, width: 1.0, kind: hinge, mode: open}
- {center: [11.1, 13.525], yaw: 0.0, width: 1.1, kind: slide, mode: schedule, period: 22.0, open_time: 15.0, phase: 21.0}
carts:
- {path: [[4.75, 1.35], [13.95, 1.35], [13.95, 12.25], [4.75, 12.25]], size: [0.9, 0.55], speed: 0.39}
fire_zones:
- {center: [7.625, 15.725], size: [1.95, 1.35], intensity: [0.49, 0.67], radius: [0.2, 0.38]}
- {center: [3.075, 15.875], size: [1.25, 1.65], intensity: [0.42, 0.78], radius: [0.2, 0.3]}
- {center: [11.725, 15.875], size: [1.75, 1.45], intensity: [0.34, 0.65], radius: [0.2, 0.36]}
fire_count: [1, 2]
heat_sources:
- {center: [7.2, 17.225], size: [0.9, 0.15], temperature: 55.0, height: 0.6, kind: radiator}
spawn_zones:
- {center: [1.65, 6.8], size: [1.5, 1.5]}
smoke:
  emission: 0.81
  diffusion: 0.111
  drift: [0.003, -0.028]
  decay: 0.016
