# Ablation: no camera cue at all ("none": LiDAR-only hotspot heuristics, as the paper puts it).
env:
  perception:
    mode: none
