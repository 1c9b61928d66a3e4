# @package _global_
# biped_planar_gait_speed_window (flat soles, the learned leg modules) with a task module blind to
# the feet's turns (mode.observe_turn=false), as biped_planar_gait_speed_window_round_no_turn is on
# round feet. A flat sole's contact depends on its turn, so this asks whether leaving the turn
# unread helps the zero-shot transfer without round feet (results/biped/README.md, "The feet's
# turns unread on flat soles"). Not in the paper. One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window_no_turn env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window_no_turn
  sweeper:
    params:
      +row: biped_no_turn/unn_original,biped_servo/unn_l12_0
