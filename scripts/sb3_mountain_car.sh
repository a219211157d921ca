#!/usr/bin/env bash
# Does the paper's mountain-car result hold for a standard library's learner? Stable-Baselines3 A2C
# (its defaults) on gymnasium's MountainCarContinuous-v0 x {none, pbrs, back} x 10 seeds x 250
# episodes, shaped by pba_bench.wrappers with the paper's potentials. Both cores; outside
# reproduce_paper.sh (recorded: 88 minutes, on cores shared with other work). Resumes if interrupted.
#   bash scripts/sb3_mountain_car.sh
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-outputs/sb3_mountain_car}
start=$(date +%s)
# batch_size=5: six jobs of five runs, so the two workers stay busy to the end
pba-bench -m hydra/launcher=parallel env=mountain_car algo=sb3_a2c scheme=none,pbrs,back seed=0-9 batch_size=5 \
  hydra.sweep.dir=$OUT
python scripts/write_manifest.py "$OUT" --wall-s $(( $(date +%s) - start )) --command "bash scripts/sb3_mountain_car.sh"
echo "done in $(( $(date +%s) - start ))s"
