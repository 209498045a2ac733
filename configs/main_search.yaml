# Diagnostic (session 4, results/dev_runs/main_search): configs/main.yaml without DQfD's margin
# loss, demonstrations only in the first 150k steps as in session 3's main config. It adds to that
# config the search memory, the camera search bonus and evaluation at epsilon 0.05 (all now in
# main.yaml). The run showed those alone do not make the greedy policy drive: 7-13 FORWARD of 500 steps
# at 100k.
# fireugv ablate --configs configs/main_search.yaml --seeds 0 --steps 100000 --out runs/dev
base: main.yaml
dqn:
  demo_weight: 0.0
  shield: false     # as it ran (the shield came in session 5)
train:
  demo_until: 150000
