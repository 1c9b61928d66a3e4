# Local parallel sweeps (the multirun default): joblib, one job per core.
defaults:
  - joblib
n_jobs: 2
