# @package _global_
# Cooperative Move Plank, paper Table 5: PPO transfer, G3-G2, 0%.
defaults:
  - /robot@limbs.right: generic2
  - override /mode: ppo_transfer
  - override /robot: generic3
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/cooperative_move_plank_vanilla.unnmod
  finetune_fraction: 0.0
row:
  name: ppo_g3g2_0
  order: 4
  case: "PPO transfer"
  config: "G3-G2"
  training: "0%"
  metric: sum/near_goal
  paper: 3.57
  kept_of: ppo_original
