# Ablation: no camera cue at all ("none": LiDAR-only hotspot heuristics, as the paper puts it).
base: main.yaml
env:
  perception:
    mode: none
