# @package _global_
# Biped Walk, beyond the paper: the UNN original of the same sweep and seed (row biped/unn_original,
# trained on Leg Type 1/1) co-trained on Leg Type 1/1 and 2/2 for 30% of its budget more, half the
# simulations and frames each; its test episodes are on Leg Type 1/1.
defaults:
  - /row/biped/unn_original
  - /robot@co_limbs.left: leg_type2
  - /robot@co_limbs.right: leg_type2
  - /actuation@co_limbs.left.actuation: leg_servo
  - /actuation@co_limbs.right.actuation: leg_servo
mode:
  init_task_module: ${hydra:sweep.dir}/unn_original_seed${env.seed}/modules/biped_walk_task.unnmod
ppo:
  total_frames: 1966080       # 30% of biped_planar_gait's 6,553,600 (120 batches of 16,384)
row:
  name: unn_cotuned
  order: 10
  case: "UNN original, co-trained on Leg Type 1/1 and 2/2 for 30% more"
  training: "130%"
  paper: null
  kept_of: unn_original
