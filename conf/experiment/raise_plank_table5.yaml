# @package _global_
# Raise Plank, the paper's Table 5 (first block): every row, 3 seeds, in one multirun:
#   python train.py -m experiment=raise_plank_table5
#   python -m unn_rl.report multirun/raise_plank_table5 --out results/raise_plank --title "Raise Plank"
# Rows run in the order listed, one at a time, so each transfer finds its original's stored
# module; re-launching skips finished jobs and resumes unfinished ones. The budget per original
# run is ppo.total_frames below, not the paper's (see results/raise_plank/README.md).
defaults:
  - override /task: raise_plank
  - override /logger: local
task:
  # Training episodes are shorter than the test's, so each of the 256 simulations sees several
  # within the budget (a grasp and a lift take well under 250 steps); test episodes have the
  # paper's length (eval.time_limit), and the table's metric counts steps over all of it.
  time_limit: 250
env:
  batch_size: 256
ppo:
  # 300 batches of 16384 frames per original run (the paper: millions): at 327,680 frames the
  # UNN original did not raise the plank above the threshold in any test step, at 4,915,200 it
  # did in 966 of 1,000 (results/raise_plank/README.md, "Five times the budget").
  total_frames: 4915200
  frames_per_batch: 16384
  minibatch_size: 4096
  epochs: 4
eval:
  episodes: 100
  batch_size: 100             # one batch of simulations for all test episodes
  time_limit: 1000            # the paper's test episode length
  video_steps: 500
hydra:
  launcher:
    n_jobs: 1                 # in order, one at a time: each transfer row needs its original's module
  sweep:
    dir: multirun/raise_plank_table5
    subdir: ${row.name}_seed${env.seed}
  sweeper:
    params:
      +row: raise_plank/unn_original,raise_plank/unn_g2_0,raise_plank/unn_g2_30,raise_plank/ppo_original,raise_plank/ppo_g2_0,raise_plank/ppo_g2_100
      env.seed: 0,1,2
