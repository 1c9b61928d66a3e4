# @package _global_
# Raise Plank, paper Table 5: PPO transfer, Generic 2, 100%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: generic2
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/raise_plank_vanilla.unnmod
  finetune_fraction: 1.0
row:
  name: ppo_g2_100
  order: 5
  case: "PPO transfer"
  config: "Generic 2"
  training: "100%"
  metric: sum/raised
  paper: 80.81
  kept_of: ppo_original
