# @package _global_
# Basket-Ball, the paper's Table 5 (last block): every row, 3 seeds, in one multirun:
#   python train.py -m experiment=basket_ball_table5
#   python -m unn_rl.report multirun/basket_ball_table5 --out results/basket_ball --title "Basket-Ball"
# Rows run in the order listed, one at a time, so each transfer finds its original's stored
# module; re-launching skips finished jobs and resumes unfinished ones. The budget per original
# run is ppo.total_frames below, not the paper's (see results/basket_ball/README.md).
defaults:
  - override /task: basket_ball
  - override /logger: local
task:
  # Training episodes are shorter than the test's, so each of the 256 simulations sees several
  # throws within the budget (a catch takes about a second, 50 steps); test episodes have the
  # paper's length (eval.time_limit), and the table's metric counts steps over all of it.
  time_limit: 500
  # The intercept term in place of the approach term: it pays all through a throw for the palms
  # being under where the ball will come down (results/basket_ball/README.md, correlated noise).
  # hands_home pays for palms near their ready points, where the hand-written catcher holds them:
  # with the tendon below and without this term, the HCL task module's zero-shot transfer to
  # Kuka-Kuka kept 79% of its original over six seeds, with it 98% (results/basket_ball/README.md).
  reward_weights: {alive: 0.1, ball_still: 1.0, approach: 0.0, intercept: 1.0, hands_home: 0.5}
  home_scale: 0.5
  # A virtual hand is held within the arms' reach (0.9 m, conf/robot/kuka.yaml) by a tendon, as an
  # arm stops at full stretch: ending the episode there instead cut most of the HCL original's
  # test episodes short with the ball still up.
  reach_limit: tendon
  hand_reach: 0.9
  # The ball relative to the chassis: in the world frame a caught ball moves with the base, and a
  # policy that drives the base along the ball's velocity (as a catch asks) then drives away with it.
  ball_frame: base
env:
  batch_size: 256
ppo:
  total_frames: 983040        # 60 batches of 16384 frames per original run (the paper: millions)
  frames_per_batch: 16384
  minibatch_size: 4096
  epochs: 4
  # Returns reach the hundreds once the ball is caught: scaled critic targets keep the critic's
  # gradient from taking the whole shared gradient-norm clip; less starting noise keeps the two
  # hands where the policy puts them.
  reward_scale: 0.1
  init_log_std: -1.0
  # White noise on the command averages out within a throw, and PPO learns nothing here; noise
  # correlated over half a second moves the base far enough for a catch to depend on it.
  noise_time_constant_s: 0.5
  gamma: 0.995                # a 4-s horizon: what the hands do after a catch counts for longer
eval:
  episodes: 100
  batch_size: 100             # one batch of simulations for all test episodes
  time_limit: 2000            # test episode length (the paper's HCL kept the ball 1745 steps)
  video_steps: 250
hydra:
  launcher:
    n_jobs: 1                 # in order, one at a time: each transfer row needs its original's module
  sweep:
    dir: multirun/basket_ball_table5
    subdir: ${row.name}_seed${env.seed}
  sweeper:
    params:
      +row: basket_ball/hcl_original,basket_ball/hcl_kuka_0,basket_ball/hcl_kuka_30,basket_ball/ppo_original,basket_ball/ppo_kuka_0,basket_ball/ppo_kuka_100
      env.seed: 0,1,2
