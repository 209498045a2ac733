# Ablation: no thermal fusion, RGB flame colour only (everything else as configs/main.yaml).
base: main.yaml
env:
  perception:
    mode: rgb_only
