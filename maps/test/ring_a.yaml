# ring_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('ring', 301); the shipped sets: python maps/generate_sets.py
name: ring_a
description: Corridor loop (2 m wide) round 1 core rooms, 7 rooms in all
kind: ring
seed: 301
resolution: 0.05
walls:
- {center: [9.3, 0.075], size: [18.6, 0.15]}
- {center: [0.075, 1.95], size: [0.15, 3.6]}
- {center: [4.675, 1.95], size: [0.15, 3.6]}
- {center: [9.275, 1.95], size: [0.15, 3.6]}
- {center: [13.875, 1.95], size: [0.15, 3.6]}
- {center: [18.525, 1.95], size: [0.15, 3.6]}
- {center: [1.4, 3.825], size: [2.8, 0.15]}
- {center: [5.325, 3.825], size: [3.05, 0.15]}
- {center: [8.975, 3.825], size: [2.05, 0.15]}
- {center: [12.75, 3.825], size: [3.6, 0.15]}
- {center: [17.075, 3.825], size: [3.05, 0.15]}
- {center: [0.075, 9.25], size: [0.15, 10.7]}
- {center: [18.525, 9.25], size: [0.15, 10.7]}
- {center: [9.3, 5.975], size: [14.3, 0.15]}
- {center: [2.225, 9.25], size: [0.15, 6.4]}
- {center: [16.375, 9.25], size: [0.15, 6.4]}
- {center: [2.625, 12.525], size: [0.95, 0.15]}
- {center: [10.275, 12.525], size: [12.35, 0.15]}
- {center: [0.275, 14.675], size: [0.55, 0.15]}
- {center: [8.45, 14.675], size: [13.8, 0.15]}
- {center: [17.45, 14.675], size: [2.3, 0.15]}
- {center: [0.075, 16.6], size: [0.15, 3.7]}
- {center: [9.075, 16.6], size: [0.15, 3.7]}
- {center: [18.525, 16.6], size: [0.15, 3.7]}
- {center: [9.3, 18.525], size: [18.6, 0.15]}
doors:
- {center: [3.6, 12.525], yaw: 0.0, width: 1.0, kind: slide, mode: schedule, period: 32.0, open_time: 17.0, phase: 20.0}
- {center: [3.3, 3.825], yaw: 3.1416, width: 1.0, kind: hinge, mode: schedule, period: 36.0, open_time: 18.0, phase: 19.0}
- {center: [7.4, 3.825], yaw: 3.1416, width: 1.1, kind: slide, mode: random, toggle_rate: 0.022}
- {center: [10.475, 3.825], yaw: 3.1416, width: 0.95, kind: hinge, mode: schedule, period: 16.0, open_time: 8.0, phase: 12.0}
- {center: [15.05, 3.825], yaw: 3.1416, width: 1.0, kind: hinge, mode: schedule, period: 32.0, open_time: 22.0, phase: 20.0}
- {center: [1.05, 14.675], yaw: 0.0, width: 1.0, kind: slide, mode: schedule, period: 28.0, open_time: 19.0, phase: 24.0}
- {center: [15.825, 14.675], yaw: 0.0, width: 0.95, kind: slide, mode: open}
carts:
- {path: [[1.7, 5.45], [16.9, 5.45], [16.9, 13.05], [1.7, 13.05]], size: [0.9, 0.55], speed: 0.45}
fire_zones:
- {center: [4.275, 10.325], size: [2.25, 1.35], intensity: [0.4, 0.78], radius: [0.2, 0.34]}
- {center: [2.15, 17.225], size: [1.7, 1.25], intensity: [0.34, 0.51], radius: [0.2, 0.33]}
fire_count: [1, 3]
heat_sources:
- {center: [0.225, 11.3], size: [0.15, 1.3], temperature: 60.0, height: 0.55, kind: radiator}
- {center: [17.6, 3.975], size: [0.9, 0.15], temperature: 77.0, height: 0.75, kind: radiator}
spawn_zones:
- {center: [1.65, 1.65], size: [1.5, 1.5]}
smoke:
  emission: 0.57
  diffusion: 0.073
  drift: [-0.014, -0.02]
  decay: 0.018
