# @package _global_
# Biped Walk, paper Table 2: PPO original, Leg Type 1 on both sides, 100%.
defaults:
  - override /mode: ppo
row:
  name: ppo_original
  order: 3
  case: "PPO original"
  config: "Leg Type 1/1"
  training: "100%"
  metric: sum/distance
  paper: 29.63
  kept_of: null
