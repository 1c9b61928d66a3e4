# @package _global_
# Dual-Arm Raise Plank, paper Table 3: PPO transfer, B.Blue-B.Blue, 0%.
defaults:
  - override /mode: ppo_transfer
  - override /robot: berkeley_blue
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/dual_arm_raise_plank_vanilla.unnmod
  finetune_fraction: 0.0
row:
  name: ppo_bb_0
  order: 8
  case: "PPO transfer"
  config: "B.Blue-B.Blue"
  training: "0%"
  metric: sum/near_goal
  paper: 8.45
  kept_of: ppo_original
