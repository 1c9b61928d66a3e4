# @package _global_
# biped_0p15_actuator_gains with the forward term capped at the speed term's target: it pays the
# forward speed up to 0.15 m/s and no more. Uncapped, the reward rises with speed past the target
# and the originals walked at 0.11-0.40 m/s (results/biped/README.md, "Randomised legs in training
# at 0.15 m/s"); with the forward term weighted 0 (biped_0p15_speed_only_actuator_gains) they walk
# at the target when they walk, but fewer seeds learn to ("The speed term alone, gains
# randomised"). Capped, moving forward is still paid from the first step while the reward peaks
# at the target. Test envs never randomise. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_0p15_forward_cap_actuator_gains env.nthread=1 env.seed=<seed>
defaults:
  - biped_0p15_actuator_gains
task:
  forward_cap: ${task.target_speed}
hydra:
  sweep:
    dir: multirun/biped_0p15_forward_cap_actuator_gains
