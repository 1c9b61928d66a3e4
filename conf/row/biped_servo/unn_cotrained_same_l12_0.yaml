# @package _global_
# The control's task module (row biped_servo/unn_cotrained_same) zero-shot on Leg Type 1/2.
defaults:
  - /row/biped_servo/unn_l12_0
mode:
  task_module: ${hydra:sweep.dir}/unn_cotrained_same_seed${env.seed}/modules/biped_walk_task.unnmod
row:
  name: unn_cotrained_same_l12_0
  order: 9
  case: "UNN co-trained on 1/1 twice, transfer"
  paper: null
  kept_of: unn_cotrained_same
