# @package _global_
# Row biped/ppo_l12_0 with Leg Type 2's joints on the integrated-velocity servos too (biped_planar_gait).
defaults:
  - /row/biped/ppo_l12_0
  - /actuation@limbs.right.actuation: leg_servo
