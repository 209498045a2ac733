# Candidate (results/dev_runs/main_maxheat_s0): main.yaml with a heat crop that keeps a fire first
# seen at full heat. With main.yaml's bilinear crop (0.125 m pixels over the 0.1 m heat grid) a fire
# first held in the heat grid is 0-3 of the crop's 4096 pixels at A*'s fire threshold, and the DQN
# reached 1 of the 5 fires its heat grid held on 15 maps/val episodes, where A* reached 9 of 10
# (results/policy_trace). "max" reads each pixel from the grid's maximum within its half-diagonal.
# fireugv ablate --configs configs/main_maxheat.yaml --seeds 0 --steps 300000 --out runs/dev
base: main.yaml
env:
  observation:
    heat_crop: max
