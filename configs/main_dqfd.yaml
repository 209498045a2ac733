# The development run of session 4's configs/main.yaml (results/dev_runs/main_dqfd): today's main.yaml
# without the forward shield (dqn.shield, added in session 5). It started as main_search.yaml plus
# DQfD's large-margin loss on the A* demonstrations (Hester et al. 2018), kept for the whole run; with TD loss alone the demonstrations
# taught the value of what A* did but not to prefer it, and the greedy policy idled, sprayed or
# dithered in place (results/dev_runs/main_v1, main_ddqn, main_search).
# fireugv ablate --configs configs/main_dqfd.yaml --seeds 0 --steps 100000 --out runs/dev
base: main_search.yaml
dqn:
  demo_weight: 1.0
  shield: false
train:
  demo_until: 0
