# @package _global_
# Biped Walk on the planar biped with a gait clock (results/biped/README.md, "A gait clock", attempt
# 6b): integrated-velocity leg servos, the pelvis's tilt observed, the signed forward speed, a clock
# the task module observes with a reward for feet that keep time with it, the planar biped's alive
# terms off (lateral) or cut (height), and a longer horizon. None of these is in the paper; with
# them one UNN original of six walked and no PPO original of six. One process per seed, rows in turn:
#   python train.py -m experiment=biped_planar_gait env.nthread=1 env.seed=<seed>
#   python -m unn_rl.report multirun/biped_planar_gait --out results/biped/planar_gait --title "Biped Walk, gait clock"
defaults:
  - biped_planar
  - /actuation@robot.actuation: leg_servo
  - _self_
task:
  observe_tilt: true
  gait_period: 0.8            # s: one step per foot a period
  reward_weights: {backward: 1.0, gait: 2.0, lateral: 0.0, height: 0.2}
env:
  batch_size: 64
ppo:
  total_frames: 6553600       # 400 batches of 16384 frames (256-step segments of 64 simulations)
  gamma: 0.998
  lmbda: 0.99
  reward_scale: 0.2
  epochs: 10
  minibatch_size: 2048
hydra:
  sweep:
    dir: multirun/biped_planar_gait
  sweeper:
    params:
      +row: biped/unn_original,biped_servo/unn_l12_0,biped_servo/unn_l12_30,biped/ppo_original,biped_servo/ppo_l12_0,biped_servo/ppo_l12_100
