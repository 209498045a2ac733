# Ablation: uniform replay instead of prioritized (everything else as configs/main.yaml).
base: main.yaml
replay:
  kind: uniform
