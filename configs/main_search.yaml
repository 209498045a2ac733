# Diagnostic: configs/main.yaml plus a memory of where the camera has looked, and the standard DQN
# evaluation epsilon. The main run's greedy policy dithers between left and right turns, and its
# 8 m crop showed nothing of which floor had been searched (results/README.md):
# - perception.l_prior -1.4: floor the camera never looked at shows as faint heat (26/255) in the heat
#   crop, floor looked at once drops to 0, so the crop says where a fire may still be;
# - reward.explore_source camera: the search bonus pays per m^2 of floor the camera looks over first
#   (LiDAR maps a room through its doorway without seeing into it);
# - dqn.eval_epsilon 0.05: the evaluated policy acts at random 5 % of the time, as in Mnih et al.
#   (2015), which breaks the left-right dithering loop of a policy without memory of its last action.
# fireugv ablate --configs configs/main_search.yaml --seeds 0 --steps 100000 --out runs/dev
base: main.yaml
dqn:
  eval_epsilon: 0.05
env:
  perception:
    l_prior: -1.4
  reward:
    explore_source: camera
