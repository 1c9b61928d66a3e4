# @package _global_
# The paper's Tables 1 and 4 (Tennis): every row, 3 seeds, in one multirun:
#   python train.py -m experiment=tennis_table1
#   python -m unn_rl.report multirun/tennis_table1 --out results/tennis
# Rows run in the order listed, one at a time, so each transfer finds its original's stored
# module; re-launching skips finished jobs and resumes unfinished ones.
defaults:
  - override /task: tennis
  - override /logger: local
env:
  batch_size: 256             # the throughput benchmark's batch (benchmarks/bench_throughput.py)
ppo:
  total_frames: 1000000       # the paper's budget per original run
  frames_per_batch: 16384
  minibatch_size: 4096
  epochs: 4
eval:
  episodes: 100
hydra:
  launcher:
    n_jobs: 1                 # in order, one at a time: each transfer row needs its original's module
  sweep:
    dir: multirun/tennis_table1
    subdir: ${row.name}_seed${env.seed}
  sweeper:
    params:
      +row: tennis/unn_original,tennis/unn_bb_0,tennis/unn_bb_10,tennis/unn_g3_0,tennis/unn_g3_15,tennis/ppo_original,tennis/ppo_bb_0,tennis/ppo_bb_100,tennis/ppo_g3_100,tennis/recovery_classic_g3,tennis/recovery_residual_g3
      env.seed: 0,1,2
