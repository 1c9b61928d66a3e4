# @package _global_
# Tennis, paper Table 4: Recovery classic (Table 4), Generic-3, 100%.
defaults:
  - override /mode: recovery_classic
  - override /robot: generic3
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/tennis_task.unnmod
row:
  name: recovery_classic_g3
  order: 9
  case: "Recovery classic (Table 4)"
  config: "Generic-3"
  training: "100%"
  metric: sum/bounces
  paper: 10.87
  kept_of: unn_original
