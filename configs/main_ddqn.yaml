# Diagnostic: configs/main.yaml with Double DQN and the dueling head, everything else (the epsilon
# schedule included) unchanged, so its first 100k steps compare step for step with main's. The main
# run's greedy policy sprays or idles in place at 100k-300k steps (results/README.md): an
# overestimated SPRAY is the suspect, which double Q-learning (van Hasselt et al. 2016) corrects.
# It ran on session 3's main.yaml (its resolved config: results/dev_runs/main_ddqn/config.yaml); on
# today's main.yaml it is that config with Double DQN and dueling.
# fireugv ablate --configs configs/main_ddqn.yaml --seeds 0 --steps 100000 --out runs/dev
base: main.yaml
dqn:
  double: true
  dueling: true
