# @package _global_
# biped_planar_gait_speed_window_round through position-only analytic leg modules
# (mode.output_modules=analytic_position) and linear commands. On round feet a foot's turn does
# not touch its contact, so the modules only place each foot: Leg Type 1 (3 DoF) has no joint to
# spare, Leg Type 2 (4 DoF) one, pulled towards its knee-back task.posture rather than left to
# drift to the end of its knee's range as it did under Leg Type 1's commands (results/biped/README.md,
# "Round feet and position-only leg modules"). The 30% row (row biped_position/unn_l12_30, a learned
# correction of each analytic module) and the PPO rows are run in
# biped_planar_gait_speed_window_round_position_no_turn. Not in the paper.
# One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window_round_position env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window_round
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window_round_position
  sweeper:
    params:
      +row: biped_position/unn_original,biped_position/unn_l12_0
