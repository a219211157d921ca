#!/usr/bin/env bash
# Reproduce every experiment of the paper from scratch into outputs/paper/, on both cores.
#   bash scripts/reproduce_paper.sh            (measured: 608 s on the 2-core machine; see the MANIFEST)
# Sweeps resume: rerunning after an interruption trains only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-outputs/paper}
PAR="hydra/launcher=parallel"
SCHEMES="scheme=none,pbrs,ahead,back"
start=$(date +%s)
mkdir -p "$OUT"
step() { echo; echo "=== [$(( $(date +%s) - start ))s] $*"; }

step "mountain car, 4 schemes x 30 seeds, gymnasium's action cost (Table 1 = seeds 0-9)"
pba-bench -m $PAR env=mountain_car algo=ac_nn $SCHEMES seed=0-29 batch_size=60 hydra.sweep.dir=$OUT/mountain_car
pba-bench-report $OUT/mountain_car --seeds 0-9 --out $OUT/mountain_car_table1_seeds0-9

step "mountain car, 4 schemes x 10 seeds, the paper's written cost -|a|^2 (action_cost=1.0)"
pba-bench -m $PAR env=mountain_car algo=ac_nn $SCHEMES seed=0-9 env.action_cost=1.0 batch_size=20 \
  hydra.sweep.dir=$OUT/mountain_car_cost1

step "puddle jump, p_j = 0.2, 4 schemes x 50 seeds, aliased (paper) and alias=false"
pba-bench -m $PAR $SCHEMES seed=0-49 env.alias=true,false hydra.sweep.dir=$OUT/gridworld_p0.2

step "puddle jump, p_j in 0.1..1.0, 4 schemes x 50 seeds (the paper's second figure)"
pba-bench -m $PAR env.p_jump=0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0 $SCHEMES seed=0-49 \
  hydra.sweep.dir=$OUT/gridworld_pjump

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
