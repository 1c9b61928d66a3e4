# @package _global_
# Tennis, paper Table 1: PPO transfer, Generic-3, 100%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: generic3
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/tennis_vanilla.unnmod
  finetune_fraction: 1.0
row:
  name: ppo_g3_100
  order: 8
  case: "PPO transfer"
  config: "Generic-3"
  training: "100%"
  metric: sum/bounces
  paper: 7.57
  kept_of: ppo_original
