# @package _global_
# biped_planar_gait_speed_window_round_position_no_turn_0p15 with the training env's mass
# randomisation: each episode, each leg body's mass and rotational inertia scaled by a factor drawn
# from [0.5, 1.5]. Leg Type 2's foot follows the same commands as Leg Type 1's, and its other masses
# move the body otherwise (results/biped/README.md, "The walker's Leg Type 2 follows its commands");
# a task module trained on legs whose masses change from episode to episode may carry its gait
# over. Test envs never randomise, so the zero-shot row meets Leg Type 1/2 as the plain
# experiment's does. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_0p15_body_masses env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window_round_position_no_turn_0p15
env:
  body_mass_scales: [0.5, 1.5]
hydra:
  sweep:
    dir: multirun/biped_0p15_body_masses
  sweeper:
    params:
      +row: biped_position_no_turn/unn_original,biped_position/unn_l12_0
