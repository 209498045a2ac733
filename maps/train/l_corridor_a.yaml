# l_corridor_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('l_corridor', 105); the shipped sets: python maps/generate_sets.py
name: l_corridor_a
description: L-shaped corridor (16 m and 17.4 m legs, 2.2 m wide), 4 rooms
kind: l_corridor
seed: 105
resolution: 0.05
walls:
- {center: [8.15, 0.075], size: [16.3, 0.15]}
- {center: [0.075, 1.25], size: [0.15, 2.2]}
- {center: [16.225, 8.85], size: [0.15, 17.4]}
- {center: [1.25, 2.425], size: [2.5, 0.15]}
- {center: [4.975, 2.425], size: [3.15, 0.15]}
- {center: [9.0, 2.425], size: [2.9, 0.15]}
- {center: [12.725, 2.425], size: [2.45, 0.15]}
- {center: [0.075, 5.0], size: [0.15, 5.0]}
- {center: [4.975, 5.0], size: [0.15, 5.0]}
- {center: [9.625, 5.0], size: [0.15, 5.0]}
- {center: [13.875, 5.0], size: [0.15, 5.0]}
- {center: [6.975, 7.575], size: [13.95, 0.15]}
- {center: [13.875, 12.6], size: [0.15, 9.9]}
- {center: [12.925, 17.625], size: [3.25, 0.15]}
- {center: [15.9, 17.625], size: [0.8, 0.15]}
- {center: [11.375, 19.6], size: [0.15, 3.8]}
- {center: [16.225, 19.6], size: [0.15, 3.8]}
- {center: [13.8, 21.575], size: [5.0, 0.15]}
doors:
- {center: [2.95, 2.425], yaw: 3.1416, width: 0.9, kind: slide, mode: random, toggle_rate: 0.049}
- {center: [7.05, 2.425], yaw: 0.0, width: 1.0, kind: slide, mode: schedule, period: 36.0, open_time: 20.0, phase: 15.0}
- {center: [10.975, 2.425], yaw: 0.0, width: 1.05, kind: slide, mode: schedule, period: 20.0, open_time: 11.0, phase: 10.0}
- {center: [15.025, 17.625], yaw: 0.0, width: 0.95, kind: hinge, mode: schedule, period: 32.0, open_time: 21.0, phase: 12.0}
carts:
- {path: [[14.75, 3.85], [15.35, 3.85], [15.35, 16.05], [14.75, 16.05]], size: [0.9, 0.55], speed: 0.45}
fire_zones:
- {center: [14.025, 20.0], size: [1.85, 1.8], intensity: [0.45, 0.76], radius: [0.2, 0.31]}
fire_count: [1, 3]
heat_sources:
- {center: [12.1, 21.425], size: [1.2, 0.15], temperature: 56.0, height: 0.6, kind: radiator}
- {center: [16.075, 20.1], size: [0.15, 1.0], temperature: 80.0, height: 0.75, kind: radiator}
- {center: [13.075, 17.775], size: [1.35, 0.15], temperature: 77.0, height: 0.65, kind: radiator}
spawn_zones:
- {center: [1.35, 1.25], size: [1.3, 1.3]}
smoke:
  emission: 0.66
  diffusion: 0.105
  drift: [0.019, -0.004]
  decay: 0.031
