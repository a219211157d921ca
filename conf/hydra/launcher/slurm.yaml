# Cluster launch through Hydra's submitit plugin (pip install -e ".[cluster]"):
#   pba-bench -m hydra/launcher=slurm hydra.launcher.partition=<yours> scheme=none,pbrs,ahead,back seed=0-9
# Each job is one run (or one packed batch of runs); complete runs are skipped before submission.
defaults:
  - submitit_slurm

timeout_min: 60
cpus_per_task: 1
mem_gb: 4
nodes: 1
tasks_per_node: 1
array_parallelism: 64
