# @package _global_
# The co-tuned UNN (row biped_servo/unn_cotuned) zero-shot on Leg Type 1/2, a pairing it did not train on.
defaults:
  - /row/biped_servo/unn_l12_0
mode:
  task_module: ${hydra:sweep.dir}/unn_cotuned_seed${env.seed}/modules/biped_walk_task.unnmod
row:
  name: unn_cotuned_l12_0
  order: 11
  case: "UNN co-tuned, transfer"
  paper: null
  kept_of: unn_cotuned
