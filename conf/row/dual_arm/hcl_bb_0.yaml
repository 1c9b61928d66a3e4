# @package _global_
# Dual-Arm Raise Plank, paper Table 3: HCL transfer, B.Blue-B.Blue, 0%.
defaults:
  - override /mode: unn_transfer
  - override /robot: berkeley_blue
mode:
  task_module: ${hydra:sweep.dir}/hcl_original_seed${env.seed}/modules/dual_arm_raise_plank_task.unnmod
  finetune_fraction: 0.0
row:
  name: hcl_bb_0
  order: 1
  case: "HCL transfer"
  config: "B.Blue-B.Blue"
  training: "0%"
  metric: sum/near_goal
  paper: 1545.65
  kept_of: hcl_original
