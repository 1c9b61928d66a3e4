# @package _global_
# Dual-Arm Raise Plank, paper Table 3: PPO transfer, Kuka-B.Blue, 100%.
defaults:
  - /robot@limbs.right: berkeley_blue
  - override /mode: ppo_transfer
  - override /robot: kuka
mode:
  vanilla_module: ${hydra:sweep.dir}/ppo_original_seed${env.seed}/modules/dual_arm_raise_plank_vanilla.unnmod
  finetune_fraction: 1.0
row:
  name: ppo_kuka_bb_100
  order: 10
  case: "PPO transfer"
  config: "Kuka-B.Blue"
  training: "100%"
  metric: sum/near_goal
  paper: 147.78
  kept_of: ppo_original
