#!/usr/bin/env bash
# Beyond the paper: does look-back's advantage survive when the actor's learning rate is tuned?
#   bash scripts/lr_sensitivity.sh             (measured: 624 s with the gridworld runs already there, i.e. the 240
#   mountain-car runs on both cores; outside reproduce_paper.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-outputs/lr_sensitivity}
PAR="hydra/launcher=parallel"
SCHEMES="scheme=none,pbrs,ahead,back"
start=$(date +%s)
pba-bench -m $PAR $SCHEMES seed=0-19 algo.lr_actor=0.2,0.05,0.01,0.002 env.alias=true,false \
  hydra.sweep.dir=$OUT/gridworld
pba-bench -m $PAR env=mountain_car algo=ac_nn $SCHEMES seed=0-19 algo.lr_actor=1e-5,1e-4,1e-3 batch_size=120 \
  hydra.sweep.dir=$OUT/mountain_car
python scripts/write_manifest.py "$OUT" --wall-s $(( $(date +%s) - start )) --command "bash scripts/lr_sensitivity.sh" \
  --pack gridworld mountain_car
echo "done in $(( $(date +%s) - start ))s"
