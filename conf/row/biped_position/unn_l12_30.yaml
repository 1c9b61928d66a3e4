# @package _global_
# Row biped_servo/unn_l12_30 through position-only analytic leg modules: each leg's module is
# fine-tuned through a learned correction of it that starts at zero (prior dls_position), the task
# module frozen. Not in the paper.
defaults:
  - /row/biped_servo/unn_l12_30
mode:
  output_modules: analytic_position
