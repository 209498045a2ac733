# Candidate for the search half of the failure (measured: no better; results/policy_trace): main_maxheat.yaml
# (a fire first seen keeps its full heat in the crop) plus the way to the nearest floor still to
# search marked on the heat crop's border (observation.border_search, fireugv.mapping.frontier).
# With main_maxheat, seed 0 reached and put out every fire its heat grid held in 15 maps/val
# episodes, but its heat grid held one in only 3 of them, against A*'s 10 (results/policy_trace):
# beyond the 8 m window it has no memory of where it has not searched. A* plans to that floor.
# fireugv ablate --configs configs/main_frontier.yaml --seeds 0 --steps 300000 --out runs/dev
base: main_maxheat.yaml
env:
  observation:
    border_search: true
