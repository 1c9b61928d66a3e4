# @package _global_
# biped_0p15_body_masses with the forward term capped at the speed term's target, as
# biped_0p15_forward_cap_actuator_gains caps it on gain-randomised legs. Capped on gain-randomised
# legs, the originals walk near the target and two zero-shot transfers of three keep about 90%;
# uncapped, the mass randomisation kept more than the gains' (results/biped/README.md,
# "Randomised legs in training at 0.15 m/s"), one seed scooting past the target. Test envs never
# randomise. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_0p15_forward_cap_body_masses env.nthread=1 env.seed=<seed>
defaults:
  - biped_0p15_body_masses
task:
  forward_cap: ${task.target_speed}
hydra:
  sweep:
    dir: multirun/biped_0p15_forward_cap_body_masses
