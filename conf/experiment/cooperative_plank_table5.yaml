# @package _global_
# Cooperative Move Plank, the paper's Table 5 (second block): every row, 3 seeds, in one multirun:
#   python train.py -m experiment=cooperative_plank_table5
#   python -m unn_rl.report multirun/cooperative_plank_table5 --out results/cooperative_plank --title "Cooperative Move Plank"
# Rows run in the order listed, one at a time, so each transfer finds its original's stored
# module; re-launching skips finished jobs and resumes unfinished ones. The budget per original
# run is ppo.total_frames below, not the paper's (see results/cooperative_plank/README.md).
defaults:
  - override /task: cooperative_move_plank
  - override /logger: local
task:
  # Training episodes are shorter than the test's, so each of the 256 simulations sees several
  # within the budget (a grasp and a lift take well under 250 steps); test episodes have the
  # paper's length (eval.time_limit), and the table's metric counts steps over all of it.
  time_limit: 250
  # Each pad holds the plank by a ball joint at its centre, so the plank may turn about it: through
  # a weld the plank turns with whatever its pad does, and Generic-2's four joints cannot turn a pad
  # as Generic-3's six do. The UNN's zero-shot transfer to G3-G2 kept 56% of its original with welds
  # (six seeds), 108% with ball joints (seeds 0-2; results/cooperative_plank/README.md).
  grasp_joint: ball
env:
  batch_size: 256
ppo:
  total_frames: 4915200       # 300 batches of 16384 frames per original run
  frames_per_batch: 16384
  minibatch_size: 4096
  epochs: 4
  # Exploration noise correlated over 0.5 s (unn_rl/exploration.py): with welded pads and white
  # noise the UNN's zero-shot transfer to G3-G2 kept 40% of its original, with this 64%
  # (results/cooperative_plank/README.md).
  noise_time_constant_s: 0.5
eval:
  episodes: 100
  batch_size: 100             # one batch of simulations for all test episodes
  time_limit: 1000            # the paper's test episode length
  video_steps: 500
hydra:
  launcher:
    n_jobs: 1                 # in order, one at a time: each transfer row needs its original's module
  sweep:
    dir: multirun/cooperative_plank_table5
    subdir: ${row.name}_seed${env.seed}
  sweeper:
    params:
      +row: cooperative_plank/unn_original,cooperative_plank/unn_g3g2_0,cooperative_plank/unn_g3g2_30,cooperative_plank/ppo_original,cooperative_plank/ppo_g3g2_0,cooperative_plank/ppo_g3g2_100
      env.seed: 0,1,2
