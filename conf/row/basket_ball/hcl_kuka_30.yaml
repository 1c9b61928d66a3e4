# @package _global_
# Basket-Ball, paper Table 5: HCL transfer, Kuka-Kuka, 30%.
defaults:
  - override /mode: unn_transfer
  - override /robot: kuka
mode:
  task_module: ${hydra:sweep.dir}/hcl_original_seed${env.seed}/modules/basket_ball_task.unnmod
  finetune_fraction: 0.3
row:
  name: hcl_kuka_30
  order: 2
  case: "HCL transfer"
  config: "Kuka-Kuka"
  training: "30%"
  metric: sum/kept
  paper: 1022.17
  kept_of: hcl_original
