# @package _global_
# biped_planar_gait_speed_window on round feet: no flat soles, each leg's own foot sphere meets the
# floor. A sole's contact depends on how the foot is turned, and Leg Type 1 (no ankle) turns its
# foot otherwise than Leg Type 2 does under the same commands; a sphere's contact does not depend
# on its turn (results/biped/README.md, "Round feet in a split stance"). Two points under the hips give no support
# (doing nothing falls within 27 steps), so the feet start split, one 0.1 m ahead of its hip and
# one behind (doing nothing then lasts 904 steps on Leg Type 1/1, 1,000 on 1/2). Not in the paper.
# One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window_round env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window
task:
  sole_size: null
  stance_split: 0.2           # of the 0.5 m reach: the left foot 0.1 m ahead of its hip, the right 0.1 m behind
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window_round
