#!/usr/bin/env bash
# Resume every committed sweep under outputs/ on a copy, with the command that made it: each must
# print "N of N runs already complete, skipped; launching 0" (a copy, because a resume rewrites the
# sweep's multirun.yaml and report). Run after a change to configs, records or numerics.
#   bash scripts/check_committed_resume.sh      (18 min for the 33 sweeps before the advice study's 10, measured;
#   27.5 min for all 43 with the suite running beside it; 31.3 min for all 92, the suite's 28 included, sharing
#   the cores; packed studies are unpacked on their copies first)
set -euo pipefail
cd "$(dirname "$0")/.."
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
SCHEMES="scheme=none,pbrs,ahead,back"
status=0
. scripts/resume_copy.sh
resume() {  # resume SWEEP_FOLDER OVERRIDES...
  resume_copy "$@" || status=1
}
resume outputs/paper/mountain_car env=mountain_car algo=ac_nn $SCHEMES seed=0-29 batch_size=60
resume outputs/paper/mountain_car_cost1 env=mountain_car algo=ac_nn $SCHEMES seed=0-9 env.action_cost=1.0 batch_size=20
resume outputs/paper/gridworld_p0.2 $SCHEMES seed=0-49 env.alias=true,false
resume outputs/paper/gridworld_pjump env.p_jump=0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0 $SCHEMES seed=0-49
resume outputs/sb3_mountain_car env=mountain_car algo=sb3_a2c scheme=none,pbrs,back seed=0-9 batch_size=5
resume outputs/lr_sensitivity/gridworld $SCHEMES seed=0-19 algo.lr_actor=0.2,0.05,0.01,0.002 env.alias=true,false
resume outputs/lr_sensitivity/mountain_car env=mountain_car algo=ac_nn $SCHEMES seed=0-19 \
  algo.lr_actor=1e-5,1e-4,1e-3 batch_size=120
for algo in sb3_ppo sb3_a2c; do
  resume outputs/zoo_check/$algo env=cartpole,acrobot,mountain_car_v0,mountain_car algo=$algo algo.preset=zoo \
    budget=zoo scheme=none seed=0-4 eval_episodes=20
done
resume outputs/zoo_check/sb3_dqn env=cartpole,acrobot,mountain_car_v0 algo=sb3_dqn algo.preset=zoo budget=zoo \
  scheme=none seed=0-4 eval_episodes=20
python scripts/authors_code.py --check-resume || status=1  # the authors'-code sweeps (outputs/authors_code)
python scripts/authors_code_mountain_car.py --check-resume || status=1  # its mountain car (outputs/authors_code/mountain_car)
bash scripts/advice.sh --check-resume || status=1  # DPBA and PIES (outputs/advice)
bash scripts/suite.sh --check-resume || status=1  # the shaping suite's 28 sweeps, tuning included (outputs/suite)
exit $status
