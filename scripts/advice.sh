#!/usr/bin/env bash
# Advice from an arbitrary reward (Behboudian et al. 2020): SARSA alone, DPBA uncorrected (acts on Q),
# DPBA corrected (Q + Phi) and PIES, with good and bad advice, on their 2x2 toy and 20x20 gridworld,
# 100 seeds each, into outputs/advice/ (table.md / table.csv, a figure per task, the MANIFEST).
# Rates are the ones in their experimental_config.ini; DPBA uncorrected, which it does not list, takes
# the corrected one's. Toy: gamma 0.3, epsilon 0.1 -> 0 over 200 episodes, 100-step cap. Gridworld:
# gamma 0.99, epsilon 0.1, 400 episodes, 10,000-step cap. Resumes if interrupted. Both cores.
# Never edit this file while it runs: bash reads it as it goes.
#   bash scripts/advice.sh
#   bash scripts/advice.sh --check-resume   # resume a copy of each committed sweep: each must launch 0 runs
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-outputs/advice}
SEEDS=${SEEDS:-0-99}
MODE=${1:-run}
start=$(date +%s)
L=hydra/launcher=parallel
EX=pba_bench.examples.advice_grids
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
status=0

. scripts/resume_copy.sh
sweep() {  # sweep FOLDER OVERRIDES...: the sweep into $OUT/FOLDER, or with --check-resume on a copy of it
  local dir=$1
  shift
  if [ "$MODE" = --check-resume ]; then
    resume_copy "$OUT/$dir" "$@" || status=1
  else
    pba-bench -m $L "$@" hydra.sweep.dir="$OUT/$dir"
  fi
}

TOY="env=advice_toy algo=sarsa algo.gamma=0.3 algo.epsilon=0.1 algo.epsilon_final=0 seed=$SEEDS batch_size=50"
sweep toy/sarsa $TOY scheme=none algo.lr=0.05
sweep toy/dpba_good $TOY scheme=dpba scheme.acts_on=q,q_plus_phi scheme.advice_reward=$EX:toy_good algo.lr=0.2 \
  scheme.advice_lr=0.1
sweep toy/dpba_bad $TOY scheme=dpba scheme.acts_on=q,q_plus_phi scheme.advice_reward=$EX:toy_bad algo.lr=0.05 \
  scheme.advice_lr=0.2
sweep toy/pies_good $TOY scheme=pies scheme.advice_reward=$EX:toy_good algo.lr=0.05 scheme.advice_lr=0.2 \
  scheme.xi_episodes=50
sweep toy/pies_bad $TOY scheme=pies scheme.advice_reward=$EX:toy_bad algo.lr=0.1 scheme.advice_lr=0.2 \
  scheme.xi_episodes=5

GRID="env=advice_grid algo=sarsa algo.gamma=0.99 algo.epsilon=0.1 algo.epsilon_final=0.1 seed=$SEEDS batch_size=50"
sweep grid/sarsa $GRID scheme=none algo.lr=0.05
for advice in good bad; do
  sweep grid/dpba_$advice $GRID scheme=dpba scheme.acts_on=q,q_plus_phi scheme.advice_reward=$EX:grid_$advice algo.lr=0.1 \
    scheme.advice_lr=0.01
  sweep grid/pies_$advice $GRID scheme=pies scheme.advice_reward=$EX:grid_$advice algo.lr=0.05 scheme.advice_lr=0.5 \
    scheme.xi_episodes=100
done

if [ "$MODE" = --check-resume ]; then
  exit $status
fi
python -m pba_bench.report.advice $OUT/toy $OUT/grid --out $OUT
python scripts/write_manifest.py "$OUT" --wall-s $(( $(date +%s) - start )) --command "bash scripts/advice.sh" \
  --pack toy/sarsa toy/dpba_good toy/dpba_bad toy/pies_good toy/pies_bad grid/sarsa grid/dpba_good grid/dpba_bad \
  grid/pies_good grid/pies_bad
echo "done in $(( $(date +%s) - start ))s"
