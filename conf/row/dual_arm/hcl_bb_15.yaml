# @package _global_
# Dual-Arm Raise Plank, paper Table 3: HCL transfer, B.Blue-B.Blue, 15%.
defaults:
  - override /mode: unn_transfer
  - override /robot: berkeley_blue
mode:
  task_module: ${hydra:sweep.dir}/hcl_original_seed${env.seed}/modules/dual_arm_raise_plank_task.unnmod
  finetune_fraction: 0.15
ppo:
  # The fine-tuned output modules start quiet, as the HCL original did: from their stored log-std
  # (about -0.5, left by their Reacher training) the 15% run scored 1,086; from -1.5 1,345
  # (results/dual_arm/README.md).
  init_log_std: -1.5
row:
  name: hcl_bb_15
  order: 2
  case: "HCL transfer"
  config: "B.Blue-B.Blue"
  training: "15%"
  metric: sum/near_goal
  paper: 1547.02
  kept_of: hcl_original
