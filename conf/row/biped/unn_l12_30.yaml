# @package _global_
# Biped Walk, paper Table 2: UNN transfer, Leg Type 1 left, Leg Type 2 right, 30%.
defaults:
  - /robot@limbs.right: leg_type2
  - override /mode: unn_transfer
mode:
  task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/biped_walk_task.unnmod
  finetune_fraction: 0.3
row:
  name: unn_l12_30
  order: 2
  case: "UNN transfer"
  config: "Leg Type 1/2"
  training: "30%"
  metric: sum/distance
  paper: 44.55
  kept_of: unn_original
