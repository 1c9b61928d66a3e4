# @package _global_
# The gait-clock settings (biped_planar_gait) with legged_gym's velocity tracking added: the speed
# term, exp(-((V_f - 0.15 m/s) / 0.1 m/s)^2) at weight 2, pays a biped that stands 0.21 a step and one
# that walks at the target speed 2, where the signed speed paid the walker (8 cm/s) 0.08. Not in the
# paper. One process per seed:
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
