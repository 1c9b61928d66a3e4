# Slurm sweeps through submitit (pip install 'unn_rl[slurm]'): hydra/launcher=slurm.
defaults:
  - submitit_slurm
timeout_min: 240
cpus_per_task: 2
mem_gb: 8
nodes: 1
tasks_per_node: 1
