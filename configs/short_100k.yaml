# Issue 5's learning check: the paper's settings on a 100,000-step budget, epsilon's 1.0 -> 0.1 decay
# shortened in proportion (2/3 of the run, as the paper's 200k of 300k) so the run ends exploiting.
# fireugv train --config configs/short_100k.yaml --out runs/short_100k_s0 --seed 0
dqn:
  eps_steps: 66667
train:
  steps: 100000
