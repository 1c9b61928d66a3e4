# @package _global_
# Dual-Arm Raise Plank, paper Table 3: UNN original, Kuka-Kuka, 100%.
defaults:
  - override /mode: unn
  - override /robot: kuka
mode:
  # Eq. 15's tracking of its own commands, added to Eq. 9: trained without it, the task module
  # commanded 1.6 m/s while holding, of which the Kuka arms carried out 0.07 (results/dual_arm/README.md).
  tracking_weight: 0.5
row:
  name: unn_original
  order: 3
  case: "UNN original"
  config: "Kuka-Kuka"
  training: "100%"
  metric: sum/near_goal
  paper: 987.11
  kept_of: null
