# @package _global_
# Tennis, paper Table 1: PPO original, Kuka, 100%.
defaults:
  - override /mode: ppo
  - override /robot: kuka
row:
  name: ppo_original
  order: 5
  case: "PPO original"
  config: "Kuka"
  training: "100%"
  metric: sum/bounces
  paper: 7.89
  kept_of: null
