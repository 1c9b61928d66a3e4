# @package _global_
# Dual-Arm Raise Plank, paper Table 3: UNN original, Kuka-Kuka, 100%.
defaults:
  - override /mode: unn
  - override /robot: kuka
row:
  name: unn_original
  order: 3
  case: "UNN original"
  config: "Kuka-Kuka"
  training: "100%"
  metric: sum/near_goal
  paper: 987.11
  kept_of: null
