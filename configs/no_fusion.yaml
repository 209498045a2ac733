# Ablation: no thermal fusion, RGB flame colour only (everything else as configs/paper.yaml).
env:
  perception:
    mode: rgb_only
