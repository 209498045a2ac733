# warehouse_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('warehouse', 304); the shipped sets: python maps/generate_sets.py
name: warehouse_a
description: '23.4 x 17.4 m warehouse: 3 x 3 rack blocks between cross aisles'
kind: warehouse
seed: 304
resolution: 0.05
walls:
- {center: [11.85, 0.075], size: [23.7, 0.15]}
- {center: [0.075, 8.85], size: [0.15, 17.4]}
- {center: [23.625, 8.85], size: [0.15, 17.4]}
- {center: [1.15, 17.625], size: [2.3, 0.15]}
- {center: [13.525, 17.625], size: [20.35, 0.15]}
- {center: [0.075, 19.25], size: [0.15, 3.1]}
- {center: [5.025, 19.25], size: [0.15, 3.1]}
- {center: [2.55, 20.875], size: [5.1, 0.15]}
- {center: [5.75, 4.15], size: [3.8, 2.4]}
- {center: [5.75, 8.85], size: [3.8, 2.4]}
- {center: [5.75, 13.55], size: [3.8, 2.4]}
- {center: [11.85, 4.15], size: [3.8, 2.4]}
- {center: [11.85, 8.85], size: [3.8, 2.4]}
- {center: [11.85, 13.55], size: [3.8, 2.4]}
- {center: [17.95, 4.15], size: [3.8, 2.4]}
- {center: [17.95, 8.85], size: [3.8, 2.4]}
- {center: [17.95, 13.55], size: [3.8, 2.4]}
doors:
- {center: [2.825, 17.625], yaw: 0.0, width: 1.05, kind: hinge, mode: schedule, period: 20.0, open_time: 11.0, phase: 13.0}
carts:
- {path: [[15.45, 11.75], [20.45, 11.75], [20.45, 15.35], [15.45, 15.35]], size: [0.9, 0.55], speed: 0.3}
- {path: [[3.25, 11.75], [8.25, 11.75], [8.25, 15.35], [3.25, 15.35]], size: [0.9, 0.55], speed: 0.31}
fire_zones:
- {center: [22.15, 16.0], size: [1.6, 1.8], intensity: [0.49, 0.85], radius: [0.2, 0.36]}
- {center: [2.125, 19.65], size: [2.35, 1.1], intensity: [0.48, 0.63], radius: [0.2, 0.35]}
fire_count: [1, 1]
heat_sources:
- {center: [14.1, 13.75], size: [0.7, 1.3], temperature: 47.0, height: 1.15, kind: machinery}
- {center: [23.05, 17.475], size: [0.9, 0.15], temperature: 51.0, height: 0.65, kind: radiator}
- {center: [4.875, 19.0], size: [0.15, 1.3], temperature: 72.0, height: 0.7, kind: radiator}
spawn_zones:
- {center: [1.35, 1.35], size: [1.5, 1.5]}
smoke:
  emission: 0.44
  diffusion: 0.11
  drift: [-0.019, -0.005]
  decay: 0.034
