# Sanity check of the learner on the easy half of the task: every training episode starts 2-3 m
# (path length) from a fire, no demonstrations. If the greedy policy cannot learn to approach and
# put out a fire it starts next to, the search problem is not what holds it back.
# fireugv ablate --configs configs/dev_near_fire.yaml --seeds 0 --steps 50000 --out runs/dev
# python experiments/policy_trace.py runs/dev/dev_near_fire_s0/checkpoints/policy.pt --maps maps/train --curriculum
base: main_search.yaml
train:
  spawn_near_fire: 1.0
  spawn_near_distance: 3.0
  demo_fraction: 0.0
