# @package _global_
# The control for biped_planar_gait_cotrain: co-training with both bodies Leg Type 1/1, then zero-shot
# on Leg Type 1/2. It separates the second leg type from the other change co-training makes (a
# critic on effector states and the task observation). One process per seed:
#   python train.py -m experiment=biped_planar_gait_cotrain_control env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_cotrain
hydra:
  sweep:
    dir: multirun/biped_planar_gait_cotrain_control
  sweeper:
    params:
      +row: biped_servo/unn_cotrained_same,biped_servo/unn_cotrained_same_l12_0
