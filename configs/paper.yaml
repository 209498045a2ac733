# The paper's DQN + PER protocol (every value the paper states; the rest are the package defaults).
# One package default changes what the training envs see: train.camera_period 2, they render the
# cameras every other step (evaluation every step; results/camera_period).
# fireugv train --config configs/paper.yaml --out runs/paper_s0 --seed 0
dqn:
  hidden: 512          # conv 32 8x8/4, conv 64 4x4/2, fc 512, fc |A|
  dueling: false
  double: false
  n_step: 1
  gamma: 0.99
  lr: 1.0e-4           # Adam
  batch_size: 32
  target_update: 1000  # env steps
  eps_start: 1.0
  eps_end: 0.1
  eps_steps: 200000    # exponential decay
replay:
  kind: per
  capacity: 50000
  alpha: 0.6
  beta0: 0.4
  beta1: 1.0           # annealed over the whole run
train:
  steps: 300000
  maps: maps/train
  eval_maps: maps/val
env:
  max_steps: 500
  reward:              # +1 closer to the nearest burning fire, +5 per fire out, -0.1/step, -1/collision
    progress: 1.0
    extinguish: 5.0
    step: -0.1
    collision: -1.0
    shaping: paper
