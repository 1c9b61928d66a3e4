# @package _global_
# Dual-Arm Raise Plank, paper Table 3: UNN transfer, B.Blue-B.Blue, 15%.
defaults:
  - override /mode: unn_transfer
  - override /robot: berkeley_blue
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/dual_arm_raise_plank_task.unnmod
  finetune_fraction: 0.15
row:
  name: unn_bb_15
  order: 5
  case: "UNN transfer"
  config: "B.Blue-B.Blue"
  training: "15%"
  metric: sum/near_goal
  paper: 926.66
  kept_of: unn_original
