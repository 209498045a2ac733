# corridor_b: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('corridor', 102); the shipped sets: python maps/generate_sets.py
name: corridor_b
description: Straight 20.9 m corridor, 1.7 m wide, 3 rooms along its north side
kind: corridor
seed: 102
resolution: 0.05
walls:
- {center: [10.6, 0.075], size: [21.2, 0.15]}
- {center: [0.075, 1.0], size: [0.15, 1.7]}
- {center: [21.125, 1.0], size: [0.15, 1.7]}
- {center: [2.075, 1.925], size: [4.15, 0.15]}
- {center: [7.475, 1.925], size: [4.55, 0.15]}
- {center: [14.425, 1.925], size: [7.35, 0.15]}
- {center: [20.1, 1.925], size: [2.2, 0.15]}
- {center: [0.075, 4.2], size: [0.15, 4.4]}
- {center: [7.775, 4.2], size: [0.15, 4.4]}
- {center: [13.775, 4.2], size: [0.15, 4.4]}
- {center: [21.125, 4.2], size: [0.15, 4.4]}
- {center: [10.6, 6.475], size: [21.2, 0.15]}
doors:
- {center: [4.675, 1.925], yaw: 0.0, width: 1.05, kind: slide, mode: open}
- {center: [10.25, 1.925], yaw: 3.1416, width: 1.0, kind: slide, mode: schedule, period: 38.0, open_time: 24.0, phase: 36.0}
- {center: [18.55, 1.925], yaw: 3.1416, width: 0.9, kind: slide, mode: schedule, period: 24.0, open_time: 11.0, phase: 14.0}
carts: []
fire_zones:
- {center: [15.875, 4.625], size: [1.95, 1.35], intensity: [0.37, 0.63], radius: [0.2, 0.32]}
fire_count: [1, 3]
heat_sources:
- {center: [13.925, 4.85], size: [0.15, 1.1], temperature: 59.0, height: 0.9, kind: radiator}
- {center: [0.225, 1.25], size: [0.15, 0.9], temperature: 51.0, height: 0.6, kind: radiator}
spawn_zones:
- {center: [1.35, 1.0], size: [0.8, 0.8]}
smoke:
  emission: 0.59
  diffusion: 0.088
  drift: [0.023, -0.013]
  decay: 0.019
