# The main result's DQN+PER: the paper's settings (configs/paper.yaml) and the changes below, each found
# by a measured failure of the paper's own (results/README.md, "Deviations from the paper"):
# - geodesic progress at discount 1: the paper's straight-line "+1 when closer" is farmed by circling
#   (results/short_100k), and at discount 0.99 a robot standing still earns 0.01 d per step
#   (results/short_100k_geodesic);
# - a spawn curriculum: half of the training episodes start 2-6 m (path length) from a fire, because
#   from the maps' spawn zones fewer than 1 in 10 exploratory episodes ever reaches one; evaluation
#   (maps/val while training, maps/test after) always starts in the maps' spawn zones;
# - a search bonus of 0.2 per m^2 the LiDAR map sees for the first time: without it the greedy policy
#   stands still (runs/main_noexplore: IDLE in 480-496 of 500 steps at 54k steps, even 2-6 m from a
#   fire), because random driving costs -1 per collision and a step toward an unseen fire pays no
#   more than one away from it; bounded by the building's area, it cannot be farmed;
# - demonstrations: a quarter of the training episodes of the first 150k steps are driven by the A*
#   baseline, stored in the replay like the agent's own (fireugv.agent.demo): with the three changes
#   above but no demonstrations (runs/main_v1), navigation success on maps/val was still 0 at 100k
#   steps while the greedy policy dithered between left and right turns;
# - 3-step returns, so that the +5 of a fire put out reaches the approach faster;
# session 4 (results/dev_runs/main_search, main_dqfd): the greedy policy still dithered, idled or
# sprayed in place, hardly ever driving forward:
# - a memory of what has been searched: floor the camera never looked at is faint heat in the heat
#   crop (perception.l_prior -1.4), and the search bonus pays for floor the camera looks over first
#   (reward.explore_source camera), because LiDAR maps a room through its doorway without seeing in;
# - DQfD's large-margin loss on the demonstrations (dqn.demo_weight 1, Hester et al. 2018), kept for
#   the whole run (train.demo_until 0): with TD loss alone the demonstrations taught what A*'s
#   driving was worth but not to prefer it;
# - evaluation at epsilon 0.05 (dqn.eval_epsilon), as in Mnih et al. (2015);
# session 5 (results/dev_runs/main_dqfd, seed 0 of session 4's main.yaml: 27 collisions per test
# episode): its greedy policy pushed into walls already mapped in its crop for hundreds of steps:
# - a forward shield (dqn.shield, fireugv.agent.shield): FORWARD is not allowed while the occupancy
#   crop shows an obstacle in the robot's path over the next 0.45 m, in acting and in the learner's
#   target (A*'s front check, read from the observation);
# - the shielded path starts at the robot's centre (dqn.shield_start 0), not just outside its body:
#   seed 0 (results/dev_runs/main_shield_s0) still pushed for up to 365 steps into doors and walls its
#   shield window read as free, wedged in gaps whose edges sat beside its front half
#   (experiments/collision_probe.py); acting with the window from the centre, its 4 maps/val
#   episodes with the most collisions had 0 collision steps instead of 365, 92, 68 and 19.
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
