# @package _global_
# The gait-clock settings (biped_planar_gait): a UNN original on Leg Type 1/1, its zero-shot transfer
# to Leg Type 1/2, the same original co-trained on Leg Type 1/1 and 2/2 for 30% of its budget more
# (mode.init_task_module), and that module zero-shot on Leg Type 1/2. Seed 0 is the gait clock's one
# original that walks, under MuJoCo 4.1.0 only; under 4.0.1 and 4.2.0 it stands (results/biped/README.md).
# One process per seed:
#   python train.py -m experiment=biped_planar_gait_walker_cotune env.nthread=1 env.seed=0
defaults:
  - biped_planar_gait
hydra:
  sweep:
    dir: multirun/biped_planar_gait_walker_cotune
  sweeper:
    params:
      +row: biped/unn_original,biped_servo/unn_l12_0,biped_servo/unn_cotuned,biped_servo/unn_cotuned_l12_0
