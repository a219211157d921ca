#!/usr/bin/env bash
# Reproduce every experiment of the paper from scratch into outputs/paper/, on both cores.
#   bash scripts/reproduce_paper.sh            (measured: docs/reproducing.md#reproducing)
# Sweeps resume: rerunning after an interruption trains only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-outputs/paper}
PAR="hydra/launcher=parallel"
SCHEMES="scheme=none,pbrs,ahead,back"
# The paper reports no per-update diagnostics (diagnostics.csv) and outputs/paper holds none; they cost
# about 15 % of a 60-agent mountain-car lockstep. They never change a training byte.
NODIAG="diagnostics=false"
start=$(date +%s)
mkdir -p "$OUT"
step() { echo; echo "=== [$(( $(date +%s) - start ))s] $*"; }

# The 4 x 10 sweep at action_cost=1.0 (two jobs of 20) runs beside the 4 x 30 sweep (two jobs of 60),
# its output lines marked [cost1]: four workers on two cores, which stay busy to the end (one job of 40
# would do less work, but of three processes the scheduler gives one a core and the other two half each).
step "in the background: mountain car, 4 schemes x 10 seeds, the paper's written cost -|a|^2 (action_cost=1.0)"
setsid pba-bench -m $PAR env=mountain_car algo=ac_nn $SCHEMES $NODIAG seed=0-9 env.action_cost=1.0 batch_size=20 \
  hydra.sweep.dir=$OUT/mountain_car_cost1 > >(sed -u 's/^/[cost1] /') 2>&1 &
cost1=$!
# Its own process group (setsid), so that an interrupt or a failed step stops it and its workers too
# (a worker outlives a killed parent).
trap 'kill -- -$cost1 2>/dev/null || true' EXIT

step "mountain car, 4 schemes x 30 seeds, gymnasium's action cost (Table 1 = seeds 0-9)"
pba-bench -m $PAR env=mountain_car algo=ac_nn $SCHEMES $NODIAG seed=0-29 batch_size=60 hydra.sweep.dir=$OUT/mountain_car
pba-bench-report $OUT/mountain_car --seeds 0-9 --out $OUT/mountain_car_table1_seeds0-9

step "puddle jump, p_j = 0.2, 4 schemes x 50 seeds, aliased (paper) and alias=false"
pba-bench -m $PAR $SCHEMES $NODIAG seed=0-49 env.alias=true,false hydra.sweep.dir=$OUT/gridworld_p0.2

step "puddle jump, p_j in 0.1..1.0, 4 schemes x 50 seeds (the paper's second figure)"
pba-bench -m $PAR env.p_jump=0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0 $SCHEMES $NODIAG seed=0-49 \
  hydra.sweep.dir=$OUT/gridworld_pjump

step "waiting for the action_cost=1.0 sweep"
wait $cost1  # pba-bench's exit status: set -e stops the script if that sweep failed

step "soft Q-learning + PBRS vs Q0 + phi (Prop. 2), with and without a zero terminal potential"
pba-bench experiment=soft_q_equivalence hydra.run.dir=$OUT/soft_q_equivalence
pba-bench experiment=soft_q_equivalence scheme.terminal_potential=1.0 hydra.run.dir=$OUT/soft_q_equivalence_terminal1

step "exact analysis: J*, the best memoryless policy, its episode length"
pba-bench experiment=exact hydra.run.dir=$OUT/exact_p0.2
pba-bench experiment=exact env.alias=false hydra.run.dir=$OUT/exact_p0.2_noalias

step "MANIFEST"
python scripts/write_manifest.py "$OUT" --wall-s $(( $(date +%s) - start )) \
  --command "bash scripts/reproduce_paper.sh" --keep-curves mountain_car mountain_car_cost1 gridworld_p0.2 \
  --pack gridworld_p0.2 gridworld_pjump
echo "done in $(( $(date +%s) - start ))s: $OUT/MANIFEST"
