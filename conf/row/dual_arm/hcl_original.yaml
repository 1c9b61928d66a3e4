# @package _global_
# Dual-Arm Raise Plank, paper Table 3: HCL original, HCL, 100%.
defaults:
  - override /mode: hcl
mode:
  # Eq. 15's tracking of its own commands, added to Eq. 9: holding the plank, a task module trained
  # without it pulled the two welded effectors apart (0.23 m/s each, carried out as 0.02), which
  # costs nothing on the HCL but lifts and pulls in the plank on arms (results/dual_arm/README.md).
  tracking_weight: 0.5
ppo:
  # Less exploration noise: at the networks' own start (-0.5) the HCL original kept the plank near
  # the goal 10.95 steps of 2,000 at 4.9M frames, at -1.5 224.12 (results/dual_arm/README.md).
  # Probably because the HCL's twist, noise included, reaches the effector directly, where an
  # arm's servos and inertia smooth it (not checked).
  init_log_std: -1.5
row:
  name: hcl_original
  order: 0
  case: "HCL original"
  config: "HCL"
  training: "100%"
  metric: sum/near_goal
  paper: 1557.05
  kept_of: null
