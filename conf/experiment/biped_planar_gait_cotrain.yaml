# @package _global_
# The gait-clock settings (biped_planar_gait) with the task module co-trained on Leg Type 1/1 and
# Leg Type 2/2 (co_limbs), then run zero-shot on Leg Type 1/2, which neither body is. One process per seed:
#   python train.py -m experiment=biped_planar_gait_cotrain env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait
hydra:
  sweep:
    dir: multirun/biped_planar_gait_cotrain
  sweeper:
    params:
      +row: biped_servo/unn_cotrained,biped_servo/unn_cotrained_l12_0
