# @package _global_
# Tennis, paper Table 1: UNN transfer, Berkeley Blue, 0%.
defaults:
  - override /mode: unn_transfer
  - override /robot: berkeley_blue
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/tennis_task.unnmod
  finetune_fraction: 0.0
row:
  name: unn_bb_0
  order: 1
  case: "UNN transfer"
  config: "Berkeley Blue"
  training: "0%"
  metric: sum/bounces
  paper: 11.88
  kept_of: unn_original
