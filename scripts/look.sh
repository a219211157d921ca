#!/usr/bin/env bash
# The README's "Look at a run": look-back PBA on the gridworld, its saved policy played 100 times and
# drawn as a policy map; the one committed study that keeps its policy (--keep-policies).
#   bash scripts/look.sh            (measured: 9 s on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-outputs/look}
start=$(date +%s)
pba-bench episodes=1000 hydra.run.dir=$OUT/puddle_jump_back progress=false
pba-bench-eval $OUT/puddle_jump_back --episodes 100 --policy-map
python scripts/write_manifest.py "$OUT" --wall-s $(( $(date +%s) - start )) --command "bash scripts/look.sh" \
  --keep-policies
echo "done in $(( $(date +%s) - start ))s"
