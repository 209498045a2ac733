# storage_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('storage', 109); the shipped sets: python maps/generate_sets.py
name: storage_a
description: '17.9 x 12.7 m storage: 5 shelf rows off the north wall, 2 pallets, machinery, an office'
kind: storage
seed: 109
resolution: 0.05
walls:
- {center: [11.325, 0.075], size: [22.65, 0.15]}
- {center: [0.075, 6.5], size: [0.15, 12.7]}
- {center: [18.125, 0.825], size: [0.15, 1.35]}
- {center: [22.575, 2.2], size: [0.15, 4.1]}
- {center: [18.125, 3.35], size: [0.15, 1.8]}
- {center: [20.35, 4.325], size: [4.6, 0.15]}
- {center: [18.125, 8.625], size: [0.15, 8.45]}
- {center: [9.1, 12.925], size: [18.2, 0.15]}
- {center: [2.55, 8.0], size: [1.2, 9.7]}
- {center: [5.55, 8.0], size: [1.2, 9.7]}
- {center: [8.55, 8.0], size: [1.2, 9.7]}
- {center: [11.55, 8.0], size: [1.2, 9.7]}
- {center: [14.55, 8.0], size: [1.2, 9.7]}
- {center: [4.15, 0.6], size: [0.8, 0.9]}
- {center: [6.85, 0.6], size: [1.0, 0.9]}
doors:
- {center: [18.125, 1.975], yaw: -1.5708, width: 0.95, kind: slide, mode: random, toggle_rate: 0.052}
carts:
- {path: [[9.1, 1.35], [16.85, 1.35], [16.85, 1.95], [9.1, 1.95]], size: [0.9, 0.55], speed: 0.46}
fire_zones:
- {center: [13.05, 9.9], size: [0.8, 1.2], intensity: [0.37, 0.75], radius: [0.2, 0.33]}
- {center: [21.2, 1.8], size: [1.4, 2.1], intensity: [0.48, 0.82], radius: [0.2, 0.32]}
fire_count: [1, 2]
heat_sources:
- {center: [15.475, 8.05], size: [0.65, 1.6], temperature: 54.0, height: 1.25, kind: machinery}
- {center: [15.5, 6.125], size: [0.7, 1.25], temperature: 53.0, height: 1.3, kind: machinery}
- {center: [10.875, 9.975], size: [0.15, 1.25], temperature: 79.0, height: 0.55, kind: radiator}
spawn_zones:
- {center: [1.65, 1.65], size: [1.5, 1.5]}
smoke:
  emission: 0.48
  diffusion: 0.098
  drift: [0.021, -0.005]
  decay: 0.032
