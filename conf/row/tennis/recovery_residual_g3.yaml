# @package _global_
# Tennis, paper Table 4: Recovery residual (Table 4), Generic-3, 100%.
defaults:
  - override /mode: recovery_residual
  - override /robot: generic3
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/tennis_task.unnmod
row:
  name: recovery_residual_g3
  order: 10
  case: "Recovery residual (Table 4)"
  config: "Generic-3"
  training: "100%"
  metric: sum/bounces
  paper: 14.5
  kept_of: unn_original
