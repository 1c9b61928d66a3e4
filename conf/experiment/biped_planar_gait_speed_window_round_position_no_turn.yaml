# @package _global_
# biped_planar_gait_speed_window_round_position with a task module blind to the feet's turns
# (mode.observe_turn=false). Through the same foot commands, Leg Type 2's foot turns less than Leg
# Type 1's as it goes back under the pelvis (pitch encoding 0.18-0.32 rad against 0.53-0.83), and
# the zero-shot task module then drives the rear foot farther back until the biped falls
# (results/biped/README.md, "The feet's turns unread"). On round feet the turn carries nothing
# about the task. Its PPO rows (joint actions: no leg module, no turn to leave unread) compose as the
# round-feet experiment's do, so this one sweep is the whole of Table 2 on these feet. Not in the
# paper. One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window_round_position_no_turn env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window_round_position
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window_round_position_no_turn
  sweeper:
    params:
      +row: biped_position_no_turn/unn_original,biped_position/unn_l12_0,biped_position/unn_l12_30,biped/ppo_original,biped_servo/ppo_l12_0,biped_servo/ppo_l12_100
