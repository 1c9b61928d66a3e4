# @package _global_
# biped_0p15_forward_cap_actuator_gains with the leg joints' gains drawn from [0.5, 1.5] instead of
# [0.7, 1.3]. Under the narrower range the zero-shot transfers on Leg Type 1/2 keep 75-80% over six
# seeds, two to three seeds about 90% and one falling in every episode (results/biped/README.md,
# "The forward term capped at the target"); a task module trained on legs that carry out its
# commands up to half as fast or half as fast again may rely less on Leg Type 1's response. Test
# envs never randomise. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_0p15_forward_cap_wide_actuator_gains env.nthread=1 env.seed=<seed>
defaults:
  - biped_0p15_forward_cap_actuator_gains
env:
  actuator_gains: [0.5, 1.5]
hydra:
  sweep:
    dir: multirun/biped_0p15_forward_cap_wide_actuator_gains
