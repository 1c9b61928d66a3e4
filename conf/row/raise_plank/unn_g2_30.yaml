# @package _global_
# Raise Plank, paper Table 5: UNN transfer, Generic 2, 30%.
defaults:
  - override /mode: unn_transfer
  - override /robot: generic2
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/raise_plank_task.unnmod
  finetune_fraction: 0.3
row:
  name: unn_g2_30
  order: 2
  case: "UNN transfer"
  config: "Generic 2"
  training: "30%"
  metric: sum/raised
  paper: 723.65
  kept_of: unn_original
