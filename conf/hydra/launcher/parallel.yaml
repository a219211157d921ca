# Local parallelism on all cores through Hydra's joblib plugin (pip install -e ".[parallel]"):
#   pba-bench -m hydra/launcher=parallel scheme=none,pbrs,ahead,back seed=0-49
# One process per core; BLAS and torch are pinned to one thread per worker by pba-bench itself.
defaults:
  - joblib

n_jobs: -1
