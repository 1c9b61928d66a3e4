# @package _global_
# biped_planar_gait_speed_window_round_position_no_turn with the speed term's target and width at
# the 0.15 m/s and 0.1 m/s its experiments were meant to ask for. task.target_speed and
# task.speed_std are in the reward's length units, and from biped_planar on a length unit is
# 0.1 m, so every velocity-tracking experiment before this one paid most for 0.015 m/s, std 0.01 m/s:
# a walk at 0.08 m/s earned none of the term, and the originals crept at about its target
# (results/biped/README.md, "The speed term's target was a tenth of what was meant"). Not in the
# paper. One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window_round_position_no_turn_0p15 env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window_round_position_no_turn
task:
  target_speed: 1.5           # length units a second: 0.15 m/s at length_unit 0.1
  speed_std: 1.0              # 0.1 m/s
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window_round_position_no_turn_0p15
