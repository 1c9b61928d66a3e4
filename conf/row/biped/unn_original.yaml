# @package _global_
# Biped Walk, paper Table 2: UNN original, Leg Type 1 on both sides, 100%.
defaults:
  - override /mode: unn
row:
  name: unn_original
  order: 0
  case: "UNN original"
  config: "Leg Type 1/1"
  training: "100%"
  metric: sum/distance
  paper: 49.74
  kept_of: null
