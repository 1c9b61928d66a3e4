# @package _global_
# Raise Plank, paper Table 5: UNN transfer, Generic 2, 0%.
defaults:
  - override /mode: unn_transfer
  - override /robot: generic2
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/raise_plank_task.unnmod
  finetune_fraction: 0.0
row:
  name: unn_g2_0
  order: 1
  case: "UNN transfer"
  config: "Generic 2"
  training: "0%"
  metric: sum/raised
  paper: 244.64
  kept_of: unn_original
