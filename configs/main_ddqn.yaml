# Diagnostic: configs/main.yaml with Double DQN and the dueling head, everything else (the epsilon
# schedule included) unchanged, so its first 100k steps compare step for step with main's. The main
# run's greedy policy sprays or idles in place at 100k-300k steps (results/README.md): an
# overestimated SPRAY is the suspect, which double Q-learning (van Hasselt et al. 2016) corrects.
# The run behind results/dev_runs/main_ddqn used an earlier main.yaml: its resolved config is
# results/dev_runs/main_ddqn/config.yaml.
# fireugv ablate --configs configs/main_ddqn.yaml --seeds 0 --steps 100000 --out runs/dev
base: main.yaml
dqn:
  double: true
  dueling: true
