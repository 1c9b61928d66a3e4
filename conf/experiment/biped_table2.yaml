# @package _global_
# The paper's Table 2 (Biped Walk): every row, 3 seeds, in one multirun:
#   python train.py -m experiment=biped_table2
#   python -m unn_rl.report multirun/biped_table2 --out results/biped --title "Biped Walk"
# Rows run in the order listed, one at a time, so each transfer finds its original's stored
# module; re-launching skips finished jobs and resumes unfinished ones. The originals use Leg
# Type 1 on both sides (robot=leg_type1); the transfers put Leg Type 2 on the right.
defaults:
  - override /task: biped_walk
  - override /robot: leg_type1
  - override /logger: local
env:
  batch_size: 256             # the throughput benchmark's batch (benchmarks/bench_throughput.py)
ppo:
  total_frames: 1000000       # per original run (the Tennis tables' budget)
  frames_per_batch: 16384
  minibatch_size: 4096
  epochs: 4
  # The policies' starting exploration noise, std 0.08 of the action range (UNN and PPO alike): at
  # the default -0.5 (std 0.6) the noise alone toppled the biped within about 35 steps and neither
  # learned to stand in 1M frames here; at -2.5 the UNN stood 4x longer after 330k frames.
  init_log_std: -2.5
eval:
  episodes: 100
  batch_size: 100             # the 100 test episodes in one batch
hydra:
  launcher:
    n_jobs: 1                 # in order, one at a time: each transfer row needs its original's module
  sweep:
    dir: multirun/biped_table2
    subdir: ${row.name}_seed${env.seed}
  sweeper:
    params:
      +row: biped/unn_original,biped/unn_l12_0,biped/unn_l12_30,biped/ppo_original,biped/ppo_l12_0,biped/ppo_l12_100
      env.seed: 0,1,2
