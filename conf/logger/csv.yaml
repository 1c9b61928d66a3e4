# The CSV record only (no wandb): quickest, e.g. for tests.
csv: progress.csv
progress_bar: true
wandb:
  enabled: false
