# @package _global_
# Cooperative Move Plank, paper Table 5: UNN original, G3-G3, 100%.
defaults:
  - override /mode: unn
  - override /robot: generic3
row:
  name: unn_original
  order: 0
  case: "UNN original"
  config: "G3-G3"
  training: "100%"
  metric: sum/near_goal
  paper: 552.68
  kept_of: null
