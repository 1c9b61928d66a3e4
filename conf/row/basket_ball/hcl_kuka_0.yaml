# @package _global_
# Basket-Ball, paper Table 5: HCL transfer, Kuka-Kuka, 0%.
defaults:
  - override /mode: unn_transfer
  - override /robot: kuka
mode:
  task_module: ${hydra:sweep.dir}/hcl_original_seed${env.seed}/modules/basket_ball_task.unnmod
  finetune_fraction: 0.0
row:
  name: hcl_kuka_0
  order: 1
  case: "HCL transfer"
  config: "Kuka-Kuka"
  training: "0%"
  metric: sum/kept
  paper: 749.58
  kept_of: hcl_original
