# @package _global_
# biped_0p15_body_masses with the forward term capped at the speed term's target, as
# biped_0p15_forward_cap_actuator_gains caps it on gain-randomised legs. Capped on gain-randomised
# legs, the originals walk near the target and zero-shot keeps 75% over six seeds; uncapped, the
# mass randomisation kept more than the gains' (results/biped/README.md, "Randomised legs in
# training at 0.15 m/s"), one seed scooting past the target. Capped, it keeps 43% ("The forward
# cap on mass-randomised legs"). Test envs never randomise. Not in the paper. One process per seed:
#   python train.py -m experiment=biped_0p15_forward_cap_body_masses env.nthread=1 env.seed=<seed>
defaults:
  - biped_0p15_body_masses
task:
  forward_cap: ${task.target_speed}
hydra:
  sweep:
    dir: multirun/biped_0p15_forward_cap_body_masses
