# Diagnostic (results/dev_runs/main_search): configs/main.yaml without DQfD's margin loss and the
# forward shield, demonstrations only in the first 150k steps. It measures the search memory, the
# camera search bonus and evaluation at epsilon 0.05 without them: 7-13 FORWARD of 500 steps at 100k.
# fireugv ablate --configs configs/main_search.yaml --seeds 0 --steps 100000 --out runs/dev
base: main.yaml
dqn:
  demo_weight: 0.0
  shield: false
train:
  demo_until: 150000
