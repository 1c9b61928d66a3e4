# @package _global_
# The gait-clock settings (biped_planar_gait) with legged_gym's velocity tracking added: the speed
# term, exp(-((V_f - target_speed) / speed_std)^2) at weight 2, pays a biped that stands 0.21 a step and
# one at the target speed 2. Its target and std are in length units a second, and biped_planar's
# length unit is 0.1 m: this experiment and those built on it ask for 0.015 m/s, std 0.01 m/s, not the
# 0.15 and 0.1 m/s meant (biped_planar_gait_speed_window_round_position_no_turn_0p15 asks for those);
# kept as run, so that their results reproduce. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait
task:
  reward_weights: {speed: 2.0}
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed
  sweeper:
    params:
      +row: biped/unn_original,biped_servo/unn_l12_0
