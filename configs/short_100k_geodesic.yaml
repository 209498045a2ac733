# configs/short_100k.yaml with the geodesic potential-based progress term instead of the paper's
# "+1 for getting closer (straight line)": walls no longer pay for pressing toward a fire in the next
# room, and circling near a fire earns nothing (Ng et al. 1999: the optimal policy is unchanged).
# fireugv train --config configs/short_100k_geodesic.yaml --out runs/short_100k_geo_s0 --seed 0
dqn:
  eps_steps: 66667
train:
  steps: 100000
env:
  reward:
    shaping: geodesic
