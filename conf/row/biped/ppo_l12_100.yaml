# @package _global_
# Biped Walk, paper Table 2: PPO transfer, Leg Type 1 left, Leg Type 2 right, 100%.
defaults:
  - /robot@limbs.right: leg_type2
  - override /mode: ppo_transfer
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/biped_walk_vanilla.unnmod
  finetune_fraction: 1.0
row:
  name: ppo_l12_100
  order: 5
  case: "PPO transfer"
  config: "Leg Type 1/2"
  training: "100%"
  metric: sum/distance
  paper: 31.67
  kept_of: ppo_original
