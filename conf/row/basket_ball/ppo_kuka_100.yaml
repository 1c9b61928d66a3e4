# @package _global_
# Basket-Ball, paper Table 5: PPO transfer, Kuka-Kuka, 100%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: kuka
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/basket_ball_vanilla.unnmod
  finetune_fraction: 1.0
row:
  name: ppo_kuka_100
  order: 5
  case: "PPO transfer"
  config: "Kuka-Kuka"
  training: "100%"
  metric: sum/kept
  paper: 478.85
  kept_of: ppo_original
