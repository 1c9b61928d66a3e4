# @package _global_
# biped_0p15_actuator_gains with the speed term as the only pay for moving forward: the forward
# and backward terms weighted 0. With them, the reward rises with speed past the 0.15 m/s target
# (the forward term pays a length unit a second, the speed term at most 2 a step), so the originals
# walk at whatever speed their seed found (0.11-0.40 m/s in results/biped/README.md, "Randomised
# legs in training at 0.15 m/s"); paid only for tracking the target, an original on legs whose
# gains change from episode to episode must hold 0.15 m/s through them, as a transfer must through
# Leg Type 2. Test envs never randomise. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_0p15_speed_only_actuator_gains env.nthread=1 env.seed=<seed>
defaults:
  - biped_0p15_actuator_gains
task:
  reward_weights:
    forward: 0.0
    backward: 0.0
hydra:
  sweep:
    dir: multirun/biped_0p15_speed_only_actuator_gains
