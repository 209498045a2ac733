# corridor_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('corridor', 101); the shipped sets: python maps/generate_sets.py
name: corridor_a
description: Straight 19.4 m corridor, 2.4 m wide, 3 rooms along its north side
kind: corridor
seed: 101
resolution: 0.05
walls:
- {center: [9.85, 0.075], size: [19.7, 0.15]}
- {center: [0.075, 1.35], size: [0.15, 2.4]}
- {center: [19.625, 1.35], size: [0.15, 2.4]}
- {center: [1.45, 2.625], size: [2.9, 0.15]}
- {center: [6.625, 2.625], size: [5.55, 0.15]}
- {center: [13.525, 2.625], size: [6.05, 0.15]}
- {center: [18.675, 2.625], size: [2.05, 0.15]}
- {center: [0.075, 5.0], size: [0.15, 4.6]}
- {center: [7.275, 5.0], size: [0.15, 4.6]}
- {center: [13.875, 5.0], size: [0.15, 4.6]}
- {center: [19.625, 5.0], size: [0.15, 4.6]}
- {center: [9.85, 7.375], size: [19.7, 0.15]}
doors:
- {center: [3.375, 2.625], yaw: 3.1416, width: 0.95, kind: slide, mode: schedule, period: 40.0, open_time: 22.0, phase: 15.0}
- {center: [9.95, 2.625], yaw: 0.0, width: 1.1, kind: slide, mode: schedule, period: 24.0, open_time: 13.0, phase: 8.0}
- {center: [17.1, 2.625], yaw: 0.0, width: 1.1, kind: hinge, mode: random, toggle_rate: 0.053}
carts:
- {path: [[4.15, 1.05], [18.05, 1.05], [18.05, 1.65], [4.15, 1.65]], size: [0.9, 0.55], speed: 0.31}
fire_zones:
- {center: [11.75, 5.375], size: [1.8, 2.45], intensity: [0.38, 0.55], radius: [0.2, 0.34]}
fire_count: [1, 1]
heat_sources:
- {center: [10.375, 7.225], size: [1.15, 0.15], temperature: 69.0, height: 0.9, kind: radiator}
- {center: [13.725, 5.4], size: [0.15, 1.0], temperature: 61.0, height: 0.55, kind: radiator}
- {center: [19.475, 3.825], size: [0.15, 1.15], temperature: 67.0, height: 0.65, kind: radiator}
spawn_zones:
- {center: [1.35, 1.35], size: [1.5, 1.5]}
smoke:
  emission: 0.85
  diffusion: 0.076
  drift: [0.009, -0.008]
  decay: 0.031
