# l_corridor_b: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('l_corridor', 106); the shipped sets: python maps/generate_sets.py
name: l_corridor_b
description: L-shaped corridor (19 m and 20.9 m legs, 1.9 m wide), 4 rooms
kind: l_corridor
seed: 106
resolution: 0.05
walls:
- {center: [9.65, 0.075], size: [19.3, 0.15]}
- {center: [0.075, 1.1], size: [0.15, 1.9]}
- {center: [19.225, 10.6], size: [0.15, 20.9]}
- {center: [0.425, 2.125], size: [0.85, 0.15]}
- {center: [3.525, 2.125], size: [3.45, 0.15]}
- {center: [9.075, 2.125], size: [5.85, 0.15]}
- {center: [15.1, 2.125], size: [4.3, 0.15]}
- {center: [0.075, 3.95], size: [0.15, 3.5]}
- {center: [4.675, 3.95], size: [0.15, 3.5]}
- {center: [10.225, 3.95], size: [0.15, 3.5]}
- {center: [17.175, 3.95], size: [0.15, 3.5]}
- {center: [8.625, 5.775], size: [17.25, 0.15]}
- {center: [17.175, 13.45], size: [0.15, 15.2]}
- {center: [16.425, 21.125], size: [2.25, 0.15]}
- {center: [18.9, 21.125], size: [0.8, 0.15]}
- {center: [15.375, 23.05], size: [0.15, 3.7]}
- {center: [19.225, 23.05], size: [0.15, 3.7]}
- {center: [17.3, 24.975], size: [4.0, 0.15]}
doors:
- {center: [1.325, 2.125], yaw: 0.0, width: 0.95, kind: slide, mode: schedule, period: 18.0, open_time: 12.0, phase: 9.0}
- {center: [5.7, 2.125], yaw: 0.0, width: 0.9, kind: hinge, mode: schedule, period: 18.0, open_time: 9.0, phase: 7.0}
- {center: [12.475, 2.125], yaw: 0.0, width: 0.95, kind: hinge, mode: schedule, period: 20.0, open_time: 12.0, phase: 13.0}
- {center: [18.025, 21.125], yaw: 0.0, width: 0.95, kind: hinge, mode: open}
carts: []
fire_zones:
- {center: [17.05, 23.45], size: [1.7, 1.7], intensity: [0.36, 0.68], radius: [0.2, 0.32]}
fire_count: [1, 2]
heat_sources:
- {center: [15.525, 22.5], size: [0.15, 1.4], temperature: 59.0, height: 0.85, kind: radiator}
- {center: [19.075, 23.775], size: [0.15, 1.35], temperature: 49.0, height: 0.55, kind: radiator}
spawn_zones:
- {center: [1.35, 1.1], size: [1.0, 1.0]}
smoke:
  emission: 0.86
  diffusion: 0.092
  drift: [-0.013, -0.005]
  decay: 0.025
