# The main result's DQN+PER: the paper's settings (configs/paper.yaml) with these changes. The
# evidence for each is in results/README.md, "Deviations from the paper".
# - reward.shaping geodesic, reward.gamma 1: progress is the path length to the nearest burning fire
#   round the static building, at discount 1 (straight-line progress pays for circling; at 0.99
#   standing still pays);
# - train.spawn_near_fire 0.5, spawn_near_distance 6: half of the training episodes start 2-6 m
#   (path length) from a fire; evaluation always starts in the maps' spawn zones;
# - reward.explore 0.2, explore_source camera: 0.2 per m^2 of floor the camera looks over first,
#   bounded by the building's area;
# - perception.l_prior -1.4: floor the camera never looked at is faint heat in the heat crop (the
#   observation's memory of where it has searched);
# - train.demo_fraction 0.25, demo_until 0: a quarter of the training episodes are driven by the A*
#   baseline (fireugv.agent.demo), stored in the replay like the agent's own;
# - dqn.demo_weight 1: DQfD's large-margin loss on those transitions (Hester et al. 2018);
# - dqn.n_step 3: 3-step returns;
# - dqn.eval_epsilon 0.05: evaluation at epsilon 0.05 (Mnih et al. 2015);
# - dqn.shield, shield_start 0: FORWARD is not allowed while the occupancy crop shows an obstacle in
#   the robot's path over the next 0.45 m from its centre, in acting and in the learner's target
#   (fireugv.agent.shield).
# fireugv train --config configs/main.yaml --out runs/main_s0 --seed 0
base: paper.yaml
dqn:
  n_step: 3
  eval_epsilon: 0.05
  demo_weight: 1.0
  shield: true
  shield_start: 0.0
train:
  spawn_near_fire: 0.5
  spawn_near_distance: 6.0
  demo_fraction: 0.25
  demo_until: 0
env:
  perception:
    l_prior: -1.4
  reward:
    shaping: geodesic
    gamma: 1.0
    explore: 0.2
    explore_source: camera
