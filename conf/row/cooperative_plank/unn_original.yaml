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
row:
  name: unn_original
  order: 0
  case: "UNN original"
  config: "G3-G3"
  training: "100%"
  metric: sum/near_goal
  paper: 552.68
  kept_of: null
