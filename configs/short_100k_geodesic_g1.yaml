# configs/short_100k_geodesic.yaml with the shaping's discount at 1: progress = d_before - d_after on
# path distances. With gamma 0.99 a robot that stands still earns (1 - gamma) * d per step (+0.12 at
# 12 m, more than the 0.1 step cost), which breaks the tie between the policies that find no fire in
# favour of idling far away; at 1 a still robot earns 0 and a loop nets 0.
dqn:
  eps_steps: 66667
train:
  steps: 100000
env:
  reward:
    shaping: geodesic
    gamma: 1.0
