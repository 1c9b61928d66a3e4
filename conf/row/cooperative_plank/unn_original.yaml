# @package _global_
# Cooperative Move Plank, paper Table 5: UNN original, G3-G3, 100%.
defaults:
  - override /mode: unn
  - override /robot: generic3
mode:
  # Eq. 15's tracking of its own commands, added to Eq. 9: trained without it (4.9M frames), the
  # task module commanded 1.3 m/s of which the G3 arms carried out 0.28, relying on how G3's
  # saturated joints move, and kept 4% on G3-G2 (results/cooperative_plank/README.md).
  tracking_weight: 0.5
  # A penalty on the two arms' commanded stretch that they do not carry out (unn_rl/squeeze.py):
  # with ball-joint pads it raised the original from 721.6 to 904.9 steps near the goal, and the
  # zero-shot transfer from 782.5 to 902.8 (seeds 0-2, results/cooperative_plank/README.md).
  squeeze_weight: 0.2
row:
  name: unn_original
  order: 0
  case: "UNN original"
  config: "G3-G3"
  training: "100%"
  metric: sum/near_goal
  paper: 552.68
  kept_of: null
