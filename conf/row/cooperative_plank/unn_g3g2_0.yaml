# @package _global_
# Cooperative Move Plank, paper Table 5: UNN transfer, G3-G2, 0%.
defaults:
  - /robot@limbs.right: generic2
  - override /mode: unn_transfer
  - override /robot: generic3
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/cooperative_move_plank_task.unnmod
  finetune_fraction: 0.0
row:
  name: unn_g3g2_0
  order: 1
  case: "UNN transfer"
  config: "G3-G2"
  training: "0%"
  metric: sum/near_goal
  paper: 111.2
  kept_of: unn_original
