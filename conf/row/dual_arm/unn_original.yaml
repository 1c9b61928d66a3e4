# @package _global_
# Dual-Arm Raise Plank, paper Table 3: UNN original, Kuka-Kuka, 100%.
defaults:
  - override /mode: unn
  - override /robot: kuka
mode:
  # Eq. 15's tracking of its own commands, added to Eq. 9, with a quiet start (ppo below): the
  # original scored 1,765 and kept 99% zero-shot on B.Blue-B.Blue (96% Kuka-B.Blue), against 1,523
  # and 88% (98%) without either; tracking at the networks' own start (-0.5), where the noise alone
  # is more than the arms follow, gave 1,196 and 75% (results/dual_arm/README.md).
  tracking_weight: 0.5
ppo:
  init_log_std: -1.5
row:
  name: unn_original
  order: 3
  case: "UNN original"
  config: "Kuka-Kuka"
  training: "100%"
  metric: sum/near_goal
  paper: 987.11
  kept_of: null
