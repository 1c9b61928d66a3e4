# @package _global_
# Tennis, paper Table 1: PPO transfer, Berkeley Blue, 0%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: berkeley_blue
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/tennis_vanilla.unnmod
  finetune_fraction: 0.0
row:
  name: ppo_bb_0
  order: 6
  case: "PPO transfer"
  config: "Berkeley Blue"
  training: "0%"
  metric: sum/bounces
  paper: 0.86
  kept_of: ppo_original
