# @package _global_
# Raise Plank, paper Table 5: PPO transfer, Generic 2, 0%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: generic2
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/raise_plank_vanilla.unnmod
  finetune_fraction: 0.0
row:
  name: ppo_g2_0
  order: 4
  case: "PPO transfer"
  config: "Generic 2"
  training: "0%"
  metric: sum/raised
  paper: 20.57
  kept_of: ppo_original
