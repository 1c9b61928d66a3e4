# @package _global_
# Dual-Arm Raise Plank, paper Table 3: UNN original, Kuka-Kuka, 100%.
defaults:
  - override /mode: unn
  - override /robot: kuka
# No command tracking here (mode.tracking_weight 0): with 0.5 the original scored 1,196 and kept
# 75% zero-shot on B.Blue-B.Blue, against 1,523 and 88% without (results/dual_arm/README.md).
row:
  name: unn_original
  order: 3
  case: "UNN original"
  config: "Kuka-Kuka"
  training: "100%"
  metric: sum/near_goal
  paper: 987.11
  kept_of: null
