# @package _global_
# Dual-Arm Raise Plank, paper Table 3: UNN transfer, Kuka-B.Blue, 0%.
defaults:
  - /robot@limbs.right: berkeley_blue
  - override /mode: unn_transfer
  - override /robot: kuka
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/dual_arm_raise_plank_task.unnmod
  finetune_fraction: 0.0
row:
  name: unn_kuka_bb_0
  order: 6
  case: "UNN transfer"
  config: "Kuka-B.Blue"
  training: "0%"
  metric: sum/near_goal
  paper: 1451.03
  kept_of: unn_original
