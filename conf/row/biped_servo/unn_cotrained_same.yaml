# @package _global_
# The control for row biped_servo/unn_cotrained: the same co-training (half the simulations and
# frames each, the critic on effector states) with both bodies Leg Type 1/1, so the only change
# from a single-body original is the critic's inputs and the split batch, not a second leg type.
defaults:
  - /row/biped/unn_original
  - /robot@co_limbs.left: leg_type1
  - /robot@co_limbs.right: leg_type1
  - /actuation@co_limbs.left.actuation: leg_servo
  - /actuation@co_limbs.right.actuation: leg_servo
row:
  name: unn_cotrained_same
  order: 8
  case: "UNN co-trained on Leg Type 1/1 twice (control)"
  paper: null
