# @package _global_
# Biped Walk, Table 2's rows on a planar biped: the pelvis held in the sagittal plane (no lateral
# balance), Eqs. 11-13 in the authors' length unit, a stricter fall test and a tilt test. With
# Table 2's own settings (biped_table2) no learner walked; with these both originals move forward
# in crouched shuffles, no gait (results/biped/README.md, "A planar biped"). One process per seed:
#   python train.py -m experiment=biped_planar env.nthread=1 env.seed=<seed>
#   python -m unn_rl.report multirun/biped_planar --out results/biped/planar --title "Biped Walk, planar"
defaults:
  - biped_table2
task:
  planar: true
  length_unit: 0.1            # m: Eqs. 11-13 in tenths of a metre, about the authors' units
  fall_fraction: 0.8          # the episode ends when the pelvis drops 20% of its start height
  fall_tilt: 0.6              # rad: or pitches more than this
ppo:
  total_frames: 9830400       # 600 batches of 16384 frames per original run
hydra:
  sweep:
    dir: multirun/biped_planar
