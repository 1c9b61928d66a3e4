# @package _global_
# biped_planar_gait_speed with the speed term measured over one gait period (40 policy steps, 0.8 s):
# the pelvis's displacement over the period, so that rocking back and forth in place earns what
# standing does. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed
task:
  speed_window: 40
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window
