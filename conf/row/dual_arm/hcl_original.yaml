# @package _global_
# Dual-Arm Raise Plank, paper Table 3: HCL original, HCL, 100%.
defaults:
  - override /mode: hcl
row:
  name: hcl_original
  order: 0
  case: "HCL original"
  config: "HCL"
  training: "100%"
  metric: sum/near_goal
  paper: 1557.05
  kept_of: null
