# @package _global_
# Dual-Arm Raise Plank, paper Table 3: UNN transfer, B.Blue-B.Blue, 15%.
defaults:
  - override /mode: unn_transfer
  - override /robot: berkeley_blue
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/dual_arm_raise_plank_task.unnmod
  finetune_fraction: 0.15
ppo:
  # The fine-tuned output modules start quiet, as the original did: from their stored log-std
  # (about -0.5, left by their Reacher training) the 15% run lowered the zero-shot 1,754 to 1,087;
  # from -1.5 it scored 1,750 (results/dual_arm/README.md).
  init_log_std: -1.5
row:
  name: unn_bb_15
  order: 5
  case: "UNN transfer"
  config: "B.Blue-B.Blue"
  training: "15%"
  metric: sum/near_goal
  paper: 926.66
  kept_of: unn_original
