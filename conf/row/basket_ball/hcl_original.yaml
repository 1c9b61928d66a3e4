# @package _global_
# Basket-Ball, paper Table 5: HCL original, HCL, 100%.
defaults:
  - override /mode: hcl
mode:
  robot: hcl_mounted           # the HCL hands ride on the base
row:
  name: hcl_original
  order: 0
  case: "HCL original"
  config: "HCL"
  training: "100%"
  metric: sum/kept
  paper: 1745.04
  kept_of: null
