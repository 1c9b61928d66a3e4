# @package _global_
# Raise Plank, paper Table 5: UNN original, Kuka, 100%.
defaults:
  - override /mode: unn
  - override /robot: kuka
row:
  name: unn_original
  order: 0
  case: "UNN original"
  config: "Kuka"
  training: "100%"
  metric: sum/raised
  paper: 805.7
  kept_of: null
