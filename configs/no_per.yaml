# Ablation: uniform replay instead of prioritized (everything else as configs/paper.yaml).
replay:
  kind: uniform
