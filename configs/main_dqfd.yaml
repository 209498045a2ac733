# configs/main.yaml without the forward shield (dqn.shield): the configuration behind
# results/dev_runs/main_dqfd (DQfD's large-margin loss on the A* demonstrations, Hester et al. 2018,
# kept for the whole run). Its resolved config is results/dev_runs/main_dqfd/config.yaml.
# fireugv ablate --configs configs/main_dqfd.yaml --seeds 0 --steps 100000 --out runs/dev
base: main_search.yaml
dqn:
  demo_weight: 1.0
  shield: false
train:
  demo_until: 0
