# @package _global_
# Biped Walk, beyond the paper: a UNN original trained on two bodies at once, Leg Type 1/1 and
# Leg Type 2/2 (every leg on the integrated-velocity servos), half the simulations and frames
# each; its test episodes are on Leg Type 1/1. Leg Type 1/2, the row after, is a pairing it never saw.
defaults:
  - /row/biped/unn_original
  - /robot@co_limbs.left: leg_type2
  - /robot@co_limbs.right: leg_type2
  - /actuation@co_limbs.left.actuation: leg_servo
  - /actuation@co_limbs.right.actuation: leg_servo
row:
  name: unn_cotrained
  order: 6
  case: "UNN co-trained on Leg Type 1/1 and 2/2"
  paper: null
