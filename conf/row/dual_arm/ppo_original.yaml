# @package _global_
# Dual-Arm Raise Plank, paper Table 3: PPO original, Kuka-Kuka, 100%.
defaults:
  - override /mode: ppo
  - override /robot: kuka
row:
  name: ppo_original
  order: 7
  case: "PPO original"
  config: "Kuka-Kuka"
  training: "100%"
  metric: sum/near_goal
  paper: 139.4
  kept_of: null
