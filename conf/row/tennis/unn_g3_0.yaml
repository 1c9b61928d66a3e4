# @package _global_
# Tennis, paper Table 1: UNN transfer, Generic-3, 0%.
defaults:
  - override /mode: unn_transfer
  - override /robot: generic3
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/tennis_task.unnmod
  finetune_fraction: 0.0
row:
  name: unn_g3_0
  order: 3
  case: "UNN transfer"
  config: "Generic-3"
  training: "0%"
  metric: sum/bounces
  paper: null
  kept_of: unn_original
