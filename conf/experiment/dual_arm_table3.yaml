# @package _global_
# Dual-Arm Raise Plank, the paper's Table 3: every row, 3 seeds, in one multirun:
#   python train.py -m experiment=dual_arm_table3
#   python -m unn_rl.report multirun/dual_arm_table3 --out results/dual_arm --title "Dual-Arm Raise Plank"
# Rows run in the order listed, one at a time, so each transfer finds its original's stored
# module; re-launching skips finished jobs and resumes unfinished ones. The budget per original
# run is ppo.total_frames below, not the paper's (see results/dual_arm/README.md).
defaults:
  - override /task: dual_arm_raise_plank
  - override /logger: local
task:
  # Training episodes are shorter than the test's, so each of the 256 simulations sees several
  # within the budget (a grasp and a lift take well under 500 steps); test episodes have the
  # paper's length (eval.time_limit), and the table's metric counts steps over all of it.
  time_limit: 500
env:
  batch_size: 256
ppo:
  total_frames: 4915200       # 300 batches of 16384 frames per original run: at 327680 no row learned the raise
  frames_per_batch: 16384
  minibatch_size: 4096
  epochs: 4
eval:
  episodes: 100
  batch_size: 100             # one batch of simulations for all test episodes
  time_limit: 2000            # the paper's test episode length
  video_steps: 500
hydra:
  launcher:
    n_jobs: 1                 # in order, one at a time: each transfer row needs its original's module
  sweep:
    dir: multirun/dual_arm_table3
    subdir: ${row.name}_seed${env.seed}
  sweeper:
    params:
      +row: dual_arm/hcl_original,dual_arm/hcl_bb_0,dual_arm/hcl_bb_15,dual_arm/unn_original,dual_arm/unn_bb_0,dual_arm/unn_bb_15,dual_arm/unn_kuka_bb_0,dual_arm/ppo_original,dual_arm/ppo_bb_0,dual_arm/ppo_bb_100,dual_arm/ppo_kuka_bb_100
      env.seed: 0,1,2
