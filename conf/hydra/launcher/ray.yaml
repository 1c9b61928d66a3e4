# Ray sweeps (pip install 'unn_rl[ray]'): hydra/launcher=ray; point init.address at a cluster.
defaults:
  - ray
ray:
  init:
    address: null
  remote:
    num_cpus: 2
