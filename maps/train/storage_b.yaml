# storage_b: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('storage', 110); the shipped sets: python maps/generate_sets.py
name: storage_b
description: '18.2 x 14.7 m storage: 6 shelf rows off the north wall, 2 pallets, machinery, an office'
kind: storage
seed: 110
resolution: 0.05
walls:
- {center: [11.425, 0.075], size: [22.85, 0.15]}
- {center: [0.075, 7.5], size: [0.15, 14.7]}
- {center: [18.425, 1.6], size: [0.15, 2.9]}
- {center: [22.775, 2.8], size: [0.15, 5.3]}
- {center: [18.425, 4.75], size: [0.15, 1.4]}
- {center: [20.6, 5.525], size: [4.5, 0.15]}
- {center: [18.425, 10.225], size: [0.15, 9.25]}
- {center: [9.25, 14.925], size: [18.5, 0.15]}
- {center: [2.35, 9.1], size: [1.0, 11.5]}
- {center: [5.05, 9.1], size: [1.0, 11.5]}
- {center: [7.75, 9.1], size: [1.0, 11.5]}
- {center: [10.45, 9.1], size: [1.0, 11.5]}
- {center: [13.15, 9.1], size: [1.0, 11.5]}
- {center: [15.85, 9.1], size: [1.0, 11.5]}
- {center: [4.05, 0.6], size: [0.8, 0.9]}
- {center: [7.15, 0.55], size: [1.2, 0.8]}
doors:
- {center: [18.425, 3.55], yaw: -1.5708, width: 1.0, kind: hinge, mode: schedule, period: 26.0, open_time: 17.0, phase: 12.0}
carts:
- {path: [[9.25, 1.45], [17.15, 1.45], [17.15, 2.05], [9.25, 2.05]], size: [0.9, 0.55], speed: 0.38}
fire_zones:
- {center: [1.05, 12.925], size: [0.6, 1.95], intensity: [0.38, 0.63], radius: [0.2, 0.35]}
fire_count: [1, 2]
heat_sources:
- {center: [16.75, 6.225], size: [0.8, 1.25], temperature: 57.0, height: 1.25, kind: machinery}
- {center: [7.225, 1.375], size: [1.05, 0.85], temperature: 59.0, height: 1.2, kind: machinery}
- {center: [2.925, 13.95], size: [0.15, 1.0], temperature: 61.0, height: 0.55, kind: radiator}
spawn_zones:
- {center: [1.65, 1.75], size: [1.5, 1.5]}
smoke:
  emission: 0.63
  diffusion: 0.094
  drift: [0.03, 0.011]
  decay: 0.035
