# @package _global_
# Row biped/unn_original through position-only analytic leg modules and linear commands
# (biped_planar_gait_speed_window_round_position): each foot is placed, its turn left free, and
# Leg Type 2's spare joint is pulled towards its task.posture fold. Not in the paper.
defaults:
  - /row/biped/unn_original
mode:
  output_modules: analytic_position
  command_space: linear
