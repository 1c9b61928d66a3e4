# @package _global_
# The co-trained UNN (row biped_servo/unn_cotrained) zero-shot on Leg Type 1/2, the pairing it did
# not train on (Leg Type 2 on the integrated-velocity servos).
defaults:
  - /row/biped_servo/unn_l12_0
mode:
  task_module: ${hydra:sweep.dir}/unn_cotrained_seed${env.seed}/modules/biped_walk_task.unnmod
row:
  name: unn_cotrained_l12_0
  order: 7
  case: "UNN co-trained, transfer"
  paper: null
  kept_of: unn_cotrained
