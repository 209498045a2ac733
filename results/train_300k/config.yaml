env:
  sim:
    physics:
      control_dt: 0.25
      max_substep_m: 0.04
    robot:
      radius: 0.25
      height: 0.3
      max_speed: 0.8
      turn_rate: 1.2
      max_accel: 4.0
      max_yaw_accel: 12.0
    spray:
      range: 1.5
      half_angle: 0.5235987755982988
      tank: 200.0
      flow: 1.0
    fire:
      growth_rate: 0.03
      suppression_rate: 0.35
      extinguish_threshold: 0.08
      sustain_steps: 3
      temperature: 600.0
      height: 0.4
      flame_height: 0.9
      min_spawn_distance: 2.0
      spawn_near_fire: 0.0
      spawn_near_distance: 5.0
    smoke:
      cell: 0.25
      level: 1.0
      extinction_rgb: 1.2
      extinction_thermal: 0.08
      temperature: 35.0
      max_density: 3.0
      initial_steps: 0
    doors:
      move_time: 1.5
      thickness: 0.06
      height: 2.0
      behaviour: map
    carts:
      height: 0.9
      clearance: 0.05
      speed_scale: 1.0
      per_loop: 1
    world:
      ambient: 20.0
      wall_height: 2.0
    lidar:
      beams: 180
      fov: 6.283185307179586
      max_range: 8.0
      min_range: 0.05
      height: 0.35
      noise_std: 0.01
      dropout: 0.01
      threads: 0
      smoke_noise_std: 0.0
    camera:
      width: 64
      height: 48
      fov_deg: 70.0
      near: 0.05
      far: 12.0
      mount_x: 0.22
      mount_y: 0.0
      mount_z: 0.45
      pitch_deg: -8.0
      noise_std: 2.0
      smoke_color:
      - 170
      - 170
      - 170
    thermal:
      width: 40
      height: 30
      fov_deg: 60.0
      mount_x: 0.22
      mount_y: -0.04
      mount_z: 0.45
      pitch_deg: -8.0
      far: 12.0
      noise_std: 0.3
      blur_sigma: 0.7
      max_temperature: 650.0
      source: render
    odometry:
      trans_noise: 0.02
      rot_noise: 0.02
      rot_per_trans_noise: 0.01
      scale_bias_std: 0.01
  mapping:
    pose: kiss_icp
    cell: 0.1
    size: 64.0
    voxel_size: 0.25
    max_range: 8.0
    min_range: 0.1
    initial_threshold: 0.1
    min_motion_th: 0.01
    max_points_per_voxel: 20
    icp_threads: 1
    min_points: 20
    densify_step: 0.05
    densify_max_gap: 0.5
    point_std: 0.05
    prior_trans_std: 0.03
    prior_rot_std: 0.03
    prior_rot_per_m: 0.01
    prior_min_trans: 0.002
    prior_min_rot: 0.002
    scale_prior_steps: 5.0
    l_occ: 1.2
    l_free: -0.4
    l_min: -2.0
    l_max: 2.0
    icp:
      window: 40
      add_dist: 0.1
      add_yaw: 0.05
      voxel: 0.05
      iterations: 15
      max_dist: 0.5
      min_fitness: 0.3
    graph:
      front_end: kiss_icp
      keyframe_dist: 0.5
      keyframe_yaw: 0.35
      cloud_voxel: 0.05
      submap_keyframes: 2
      min_travel: 8.0
      search_radius: 2.0
      search_per_m: 0.05
      context_range: 8.0
      context_candidates: 3
      min_similarity: 0.6
      min_fitness: 0.7
      max_rmse: 0.05
      inlier_m: 0.1
      cooldown: 5
      robust_kernel: 1.0
      loop_min_std:
      - 0.02
      - 0.02
      - 0.01
      odom_trans_std: 0.02
      odom_rot_std: 0.02
      odom_rot_per_m: 0.005
      odom_min_std: 0.005
  perception:
    mode: fused
    hot_c: 55.0
    hot_scale_c: 12.0
    contrast_c: 25.0
    flame_hue_max: 50.0
    flame_sat_min: 0.55
    flame_val_min: 0.6
    fused_hot_c: 130.0
    threshold: 0.5
    max_range: 8.0
    clear_height: 0.8
    l_hit: 1.2
    l_miss: -0.6
    l_min: -2.0
    l_max: 4.0
    l_prior: -1.4
    doors: true
    door_hue:
    - 10.0
    - 40.0
    door_sat_min: 0.45
    door_val_max: 0.7
    door_range: 6.0
    door_z:
    - 0.15
    - 1.9
    door_frames: 2
    door_grow: 0.1
  observation:
    size: 64
    cell: 0.125
    border_heat: true
    heat_threshold: 0.5
    heat_crop: linear
    channels:
    - occupancy
    - heat
    vector:
    - velocity
    coarse_cell: 0.5
    trail_steps: 200
    border_search: false
  reward:
    progress: 1.0
    progress_epsilon: 0.01
    extinguish: 5.0
    step: -0.1
    collision: -1.0
    explore: 0.2
    explore_source: camera
    shaping: geodesic
    gamma: 1.0
  max_steps: 500
  camera_period: 1
dqn:
  hidden: 512
  dueling: false
  double: false
  n_step: 3
  gamma: 0.99
  lr: 0.0001
  adam_eps: 1.0e-08
  batch_size: 32
  target_update: 1000
  grad_clip: 10.0
  huber_delta: 1.0
  eps_start: 1.0
  eps_end: 0.1
  eps_steps: 200000
  eval_epsilon: 0.05
  demo_weight: 1.0
  demo_margin: 0.8
  shield: true
  shield_start: 0.0
  shield_ahead: 0.45
  shield_half_width: 0.27
  shield_occupied_u8: 140
replay:
  kind: per
  capacity: 50000
  alpha: 0.6
  beta0: 0.4
  beta1: 1.0
  eps: 1.0e-06
  beta_steps: 300000
learner:
  bf16: true
  channels_last: false
  compile: false
  threads: 1
  device: cpu
train:
  steps: 300000
  seed: 0
  maps: maps/train
  eval_maps: maps/val
  spawn_near_fire: 0.5
  spawn_near_distance: 6.0
  camera_period: 2
  demo_fraction: 0.25
  demo_until: 0
  n_envs: 2
  overlap: true
  executor: local
  actors: 0
  ray_address: ''
  collectors: 0
  learning_starts: 5000
  train_freq: 4
  log_every: 1000
  eval_every: 25000
  eval_episodes: 6
  checkpoint_every: 10000
  save_replay: true
heuristic:
  search: frontier
  plan_cell: 0.1
  inflate: 0.25
  clearance: 0.0
  clearance_cost: 2.0
  occupied_u8: 170
  free_u8: 90
  unknown_cost: 2.0
  heat_threshold: 150
  spray_reach: 0.75
  fire_sight: true
  fire_choice: nearest
  spray_distance: surface
  spray_cone: 0.2617993877991494
  spray_aim: 0.2617993877991494
  spray_patience: 24
  spray_forget: 0.6
  aim_tol: 0.4363323129985824
  lookahead: 0.6
  sight: 2.5
  replan_every: 4
  search_every: 10
  bump_memory: 80
  commit: true
  goal_reached: 0.4
  search_unsearched: true
  search_min: 0.3
  search_skip: 0.8
  view_range: 6.0
  view_fov: 1.3962634015954636
  view_rays: 48
  view_spacing: 0.4
  view_unknown: true
  view_unknown_weight: 1.0
  view_min_gain: 0.6
  view_time0: 0.5
  speed: 0.8
  turn_rate: 1.2
  view_keep: 0.5
  goal_timeout: 40
  blacklist_steps: 200
  blacklist_radius: 0.6
  transient_cost: 6.0
  door_wait: 30
  door_retry: 100
  doors: fallback
