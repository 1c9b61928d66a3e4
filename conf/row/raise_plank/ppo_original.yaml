# @package _global_
# Raise Plank, paper Table 5: PPO original, Kuka, 100%.
defaults:
  - override /mode: ppo
  - override /robot: kuka
row:
  name: ppo_original
  order: 3
  case: "PPO original"
  config: "Kuka"
  training: "100%"
  metric: sum/raised
  paper: 755.02
  kept_of: null
