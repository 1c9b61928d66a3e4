# @package _global_
# biped_planar_gait_speed_window_round (round feet, the learned leg modules) with a task module
# blind to the feet's turns (mode.observe_turn=false), as biped_planar_gait_speed_window_round_position_no_turn
# is through the analytic position-only modules. Learned modules can be fine-tuned on Leg Type 1/2,
# so this experiment has Table 2's 30% row. Its PPO rows compose as the round-feet experiment's do
# (PPO acts on joints: no leg module, no turn to leave unread). Not in the paper. One process per seed:
#   python train.py -m experiment=biped_planar_gait_speed_window_round_no_turn env.nthread=1 env.seed=<seed>
defaults:
  - biped_planar_gait_speed_window_round
hydra:
  sweep:
    dir: multirun/biped_planar_gait_speed_window_round_no_turn
  sweeper:
    params:
      +row: biped_no_turn/unn_original,biped_servo/unn_l12_0,biped_servo/unn_l12_30,biped/ppo_original,biped_servo/ppo_l12_0,biped_servo/ppo_l12_100
