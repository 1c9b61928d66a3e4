# @package _global_
# biped_planar_gait_speed_window_round_position_no_turn_0p15 with the training env's actuator
# randomisation: each episode, each of the six leg joints' velocity targets scaled by a gain drawn
# from [0.7, 1.3]. Through the same foot commands Leg Type 2 moves the body otherwise than Leg
# Type 1 (results/biped/README.md, "The walker's Leg Type 2 follows its commands"); a task module
# trained on legs whose response changes from episode to episode may carry its gait over. Test
# envs never randomise, so the zero-shot row meets Leg Type 1/2 as the plain experiment's does.
# Not in the paper. One process per seed:
#   python train.py -m experiment=biped_0p15_actuator_gains env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window_round_position_no_turn_0p15
env:
  actuator_gains: [0.7, 1.3]
hydra:
  sweep:
    dir: multirun/biped_0p15_actuator_gains
  sweeper:
    params:
      +row: biped_position_no_turn/unn_original,biped_position/unn_l12_0
