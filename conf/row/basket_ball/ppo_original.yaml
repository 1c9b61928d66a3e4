# @package _global_
# Basket-Ball, paper Table 5: PPO original, G3-G3, 100%.
defaults:
  - override /mode: ppo
  - override /robot: generic3
row:
  name: ppo_original
  order: 3
  case: "PPO original"
  config: "G3-G3"
  training: "100%"
  metric: sum/kept
  paper: 807.54
  kept_of: null
