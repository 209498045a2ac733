# t_junction_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('t_junction', 302); the shipped sets: python maps/generate_sets.py
name: t_junction_a
description: 'T junction: 25.2 m bar, 12.4 m stem, 9 rooms, a corner room on both'
kind: t_junction
seed: 302
resolution: 0.05
walls:
- {center: [13.55, 0.075], size: [2.4, 0.15]}
- {center: [12.425, 3.75], size: [0.15, 7.2]}
- {center: [14.675, 4.25], size: [0.15, 8.2]}
- {center: [6.25, 7.425], size: [12.5, 0.15]}
- {center: [0.075, 9.95], size: [0.15, 4.9]}
- {center: [6.475, 9.95], size: [0.15, 4.9]}
- {center: [12.425, 7.65], size: [0.15, 0.3]}
- {center: [20.05, 8.425], size: [10.9, 0.15]}
- {center: [14.675, 10.45], size: [0.15, 3.9]}
- {center: [20.225, 10.45], size: [0.15, 3.9]}
- {center: [25.425, 10.45], size: [0.15, 3.9]}
- {center: [12.425, 10.625], size: [0.15, 3.55]}
- {center: [2.05, 12.475], size: [4.1, 0.15]}
- {center: [6.175, 12.475], size: [2.15, 0.15]}
- {center: [10.375, 12.475], size: [4.25, 0.15]}
- {center: [16.325, 12.475], size: [3.45, 0.15]}
- {center: [21.0, 12.475], size: [3.7, 0.15]}
- {center: [24.7, 12.475], size: [1.6, 0.15]}
- {center: [0.075, 13.6], size: [0.15, 2.1]}
- {center: [25.425, 13.6], size: [0.15, 2.1]}
- {center: [0.725, 14.725], size: [1.45, 0.15]}
- {center: [4.7, 14.725], size: [4.7, 0.15]}
- {center: [9.375, 14.725], size: [2.45, 0.15]}
- {center: [14.125, 14.725], size: [4.95, 0.15]}
- {center: [19.9, 14.725], size: [4.8, 0.15]}
- {center: [24.4, 14.725], size: [2.2, 0.15]}
- {center: [0.075, 16.65], size: [0.15, 3.7]}
- {center: [5.325, 16.65], size: [0.15, 3.7]}
- {center: [9.625, 16.65], size: [0.15, 3.7]}
- {center: [14.075, 16.65], size: [0.15, 3.7]}
- {center: [19.675, 16.65], size: [0.15, 3.7]}
- {center: [25.425, 16.65], size: [0.15, 3.7]}
- {center: [12.75, 18.575], size: [25.5, 0.15]}
doors:
- {center: [1.9, 14.725], yaw: 0.0, width: 0.9, kind: hinge, mode: open}
- {center: [7.6, 14.725], yaw: 3.1416, width: 1.1, kind: slide, mode: schedule, period: 20.0, open_time: 12.0, phase: 4.0}
- {center: [11.125, 14.725], yaw: 0.0, width: 1.05, kind: slide, mode: schedule, period: 22.0, open_time: 12.0, phase: 10.0}
- {center: [17.05, 14.725], yaw: 3.1416, width: 0.9, kind: slide, mode: schedule, period: 36.0, open_time: 25.0, phase: 25.0}
- {center: [22.8, 14.725], yaw: 3.1416, width: 1.0, kind: slide, mode: schedule, period: 24.0, open_time: 12.0, phase: 3.0}
- {center: [4.6, 12.475], yaw: 0.0, width: 1.0, kind: slide, mode: random, toggle_rate: 0.023}
- {center: [7.75, 12.475], yaw: 0.0, width: 1.0, kind: slide, mode: schedule, period: 24.0, open_time: 12.0, phase: 23.0}
- {center: [12.425, 8.325], yaw: 1.5708, width: 1.05, kind: hinge, mode: open}
- {center: [18.6, 12.475], yaw: 3.1416, width: 1.1, kind: slide, mode: random, toggle_rate: 0.039}
- {center: [23.375, 12.475], yaw: 3.1416, width: 1.05, kind: slide, mode: random, toggle_rate: 0.059}
carts:
- {path: [[1.65, 13.3], [23.85, 13.3], [23.85, 13.9], [1.65, 13.9]], size: [0.9, 0.55], speed: 0.56}
fire_zones:
- {center: [22.05, 16.975], size: [2.5, 1.45], intensity: [0.34, 0.49], radius: [0.2, 0.34]}
- {center: [16.65, 10.025], size: [1.9, 1.85], intensity: [0.37, 0.71], radius: [0.2, 0.33]}
- {center: [7.0, 17.05], size: [1.6, 1.7], intensity: [0.36, 0.55], radius: [0.2, 0.36]}
fire_count: [1, 1]
heat_sources:
- {center: [20.375, 18.425], size: [0.95, 0.15], temperature: 73.0, height: 0.65, kind: radiator}
- {center: [16.425, 18.425], size: [1.05, 0.15], temperature: 70.0, height: 0.5, kind: radiator}
spawn_zones:
- {center: [13.55, 1.35], size: [1.2, 1.2]}
smoke:
  emission: 0.56
  diffusion: 0.078
  drift: [0.031, -0.038]
  decay: 0.024
