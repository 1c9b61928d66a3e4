# @package _global_
# Row biped_servo/unn_l12_0 through position-only analytic leg modules, as its original
# (row biped_position/unn_original) was trained.
defaults:
  - /row/biped_servo/unn_l12_0
mode:
  output_modules: analytic_position
