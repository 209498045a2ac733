# z_corridor_a: a fireugv map (format: maps/README.md)
# made by fireugv.sim.mapgen.generate('z_corridor', 202); the shipped sets: python maps/generate_sets.py
name: z_corridor_a
description: Z-shaped corridor (1.8 m wide) in a 19.6 x 13.4 m floor, 3 rooms
kind: z_corridor
seed: 202
resolution: 0.05
walls:
- {center: [5.25, 0.075], size: [10.5, 0.15]}
- {center: [0.075, 1.05], size: [0.15, 1.8]}
- {center: [10.425, 3.25], size: [0.15, 6.2]}
- {center: [4.275, 2.025], size: [8.55, 0.15]}
- {center: [0.075, 4.05], size: [0.15, 3.9]}
- {center: [8.475, 3.25], size: [0.15, 2.3]}
- {center: [8.475, 5.725], size: [0.15, 0.55]}
- {center: [4.275, 6.075], size: [8.55, 0.15]}
- {center: [8.475, 9.7], size: [0.15, 7.1]}
- {center: [14.975, 6.425], size: [9.25, 0.15]}
- {center: [10.425, 8.9], size: [0.15, 4.8]}
- {center: [15.575, 8.9], size: [0.15, 4.8]}
- {center: [19.525, 8.9], size: [0.15, 4.8]}
- {center: [11.4, 11.375], size: [2.1, 0.15]}
- {center: [14.775, 11.375], size: [2.75, 0.15]}
- {center: [18.375, 11.375], size: [2.45, 0.15]}
- {center: [19.525, 12.35], size: [0.15, 1.8]}
- {center: [14.0, 13.325], size: [11.2, 0.15]}
doors:
- {center: [8.475, 4.925], yaw: -1.5708, width: 1.05, kind: slide, mode: open}
- {center: [12.925, 11.375], yaw: 3.1416, width: 0.95, kind: slide, mode: schedule, period: 28.0, open_time: 18.0, phase: 19.0}
- {center: [16.65, 11.375], yaw: 0.0, width: 1.0, kind: slide, mode: schedule, period: 34.0, open_time: 18.0, phase: 18.0}
carts: []
fire_zones:
- {center: [6.1, 3.375], size: [1.7, 1.35], intensity: [0.33, 0.68], radius: [0.2, 0.4]}
fire_count: [1, 1]
heat_sources:
- {center: [8.325, 2.925], size: [0.15, 0.95], temperature: 50.0, height: 0.7, kind: radiator}
spawn_zones:
- {center: [1.35, 1.05], size: [0.9, 0.9]}
smoke:
  emission: 0.57
  diffusion: 0.079
  drift: [0.021, -0.004]
  decay: 0.034
