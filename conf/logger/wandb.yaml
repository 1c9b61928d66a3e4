# Online wandb logging (needs `wandb login`), plus the CSV record.
csv: progress.csv
progress_bar: true
wandb:
  enabled: true
  mode: online
  project: unn_rl
  entity: null
  group: null
  tags: []
