# @package _global_
# Tennis, paper Table 1: PPO transfer, Berkeley Blue, 100%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: berkeley_blue
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/tennis_vanilla.unnmod
  finetune_fraction: 1.0
row:
  name: ppo_bb_100
  order: 7
  case: "PPO transfer"
  config: "Berkeley Blue"
  training: "100%"
  metric: sum/bounces
  paper: 6.81
  kept_of: ppo_original
