# @package _global_
# Tennis, paper Table 1: UNN transfer, Generic-3, 15%.
defaults:
  - override /mode: unn_transfer
  - override /robot: generic3
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/tennis_task.unnmod
  finetune_fraction: 0.15
row:
  name: unn_g3_15
  order: 4
  case: "UNN transfer"
  config: "Generic-3"
  training: "15%"
  metric: sum/bounces
  paper: 18.12
  kept_of: unn_original
