# Local logging: the CSV record and a wandb run kept offline under <run_dir>/wandb
# (`wandb sync <run_dir>/wandb/offline-run-*` uploads it later).
csv: progress.csv
progress_bar: true
wandb:
  enabled: true
  mode: offline
  project: unn_rl
  entity: null
  group: null
  tags: []
