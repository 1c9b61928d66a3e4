# @package _global_
# Basket-Ball, paper Table 5: PPO transfer, Kuka-Kuka, 0%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: kuka
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/basket_ball_vanilla.unnmod
  finetune_fraction: 0.0
row:
  name: ppo_kuka_0
  order: 4
  case: "PPO transfer"
  config: "Kuka-Kuka"
  training: "0%"
  metric: sum/kept
  paper: 1.52
  kept_of: ppo_original
