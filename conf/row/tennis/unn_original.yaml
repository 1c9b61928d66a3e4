# @package _global_
# Tennis, paper Table 1: UNN original, Kuka, 100%.
defaults:
  - override /mode: unn
  - override /robot: kuka
row:
  name: unn_original
  order: 0
  case: "UNN original"
  config: "Kuka"
  training: "100%"
  metric: sum/bounces
  paper: 18.74
  kept_of: null
