# @package _global_
# biped_planar_gait_speed_window on round feet: no flat soles, each leg's own foot sphere meets the
# floor. A sole's contact depends on how the foot is turned, and Leg Type 1 (no ankle) turns its
# foot otherwise than Leg Type 2 does under the same commands; a sphere's contact does not depend
# on its turn (results/biped/README.md, "Round feet"). Not in the paper. One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window_round env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window
task:
  sole_size: null
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window_round
