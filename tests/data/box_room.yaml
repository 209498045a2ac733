name: box_room
walls:
  - {from: [0, 0], to: [10, 0]}
  - {from: [10, 0], to: [10, 6]}
  - {from: [10, 6], to: [0, 6]}
  - {from: [0, 6], to: [0, 0]}
  - {center: [5, 3], size: [0.2, 4.0]}
doors:
  - {center: [5, 5.5], yaw: 1.5708, width: 0.9, kind: slide, period: 10, open_time: 5}
fire_zones:
  - {center: [8, 3], size: [2, 2]}
spawn_zones:
  - {center: [2, 3], size: [2, 2]}
heat_sources:
  - {center: [9.7, 1], size: [0.2, 1.0], temperature: 75}
carts:
  - {path: [[2, 1], [3.5, 1], [3.5, 5], [2, 5]], speed: 0.5}
fire_count: [1, 2]
