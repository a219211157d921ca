#!/usr/bin/env bash
# Rebuild every committed report from the committed runs (no training; curves are only read):
#   bash scripts/rebuild_reports.sh            # everything
#   bash scripts/rebuild_reports.sh paper      # one part: paper, authors_code, lr, sb3, advice, zoo, suite
# Each sweep's report (pba-bench-report), then each study's own tables. The runs' curve.csv never change.
set -euo pipefail
cd "$(dirname "$0")/.."
want=${1:-all}
part() { [ "$want" = all ] || [ "$want" = "$1" ]; }
rep() { pba-bench-report "$@" > /dev/null; echo "report: $1 ${*:2}"; }

if part paper; then
  for d in mountain_car mountain_car_cost1 gridworld_p0.2 gridworld_pjump; do rep outputs/paper/$d; done
  rep outputs/paper/mountain_car --seeds 0-9 --out outputs/paper/mountain_car_table1_seeds0-9
fi
if part authors_code; then
  for d in printout pjump_authors_code mountain_car/printout mountain_car/table1; do rep outputs/authors_code/$d; done
  python scripts/authors_code.py --tables-only
  python scripts/authors_code_mountain_car.py --tables-only
fi
if part lr; then
  for d in gridworld mountain_car; do rep outputs/lr_sensitivity/$d; done
fi
if part sb3; then
  rep outputs/sb3_mountain_car
fi
if part advice; then
  for d in outputs/advice/toy/* outputs/advice/grid/*; do [ -d "$d" ] && rep "$d"; done
  python -m pba_bench.report.advice outputs/advice/toy outputs/advice/grid --out outputs/advice
fi
if part zoo; then
  for d in sb3_ppo sb3_a2c sb3_dqn; do rep outputs/zoo_check/$d; done
  python -m pba_bench.report.zoo outputs/zoo_check/sb3_ppo outputs/zoo_check/sb3_a2c outputs/zoo_check/sb3_dqn \
    --out outputs/zoo_check/table
fi
if part suite; then
  for d in outputs/suite/tuning/* outputs/suite/{cartpole,acrobot,mountain_car_v0,mountain_car,frozen_lake_8x8}/*; do
    [ -f "$d/convergence_table.md" ] && rep "$d"
  done
  tasks="outputs/suite/mountain_car_v0 outputs/suite/acrobot outputs/suite/cartpole outputs/suite/frozen_lake_8x8 outputs/suite/mountain_car"  # as suite.sh
  python -m pba_bench.report.suite table $tasks --out outputs/suite
  python -m pba_bench.report.aggregate $tasks --out outputs/suite
fi
