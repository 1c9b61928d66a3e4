# @package _global_
# Tennis, paper Table 1: UNN transfer, Berkeley Blue, 10%.
defaults:
  - override /mode: unn_transfer
  - override /robot: berkeley_blue
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/tennis_task.unnmod
  finetune_fraction: 0.1
row:
  name: unn_bb_10
  order: 2
  case: "UNN transfer"
  config: "Berkeley Blue"
  training: "10%"
  metric: sum/bounces
  paper: 17.56
  kept_of: unn_original
