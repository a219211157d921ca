#!/usr/bin/env bash
# The shaping suite: does advice help on classic sparse-reward tasks? One command, into outputs/suite/.
#   1. learning rates per task and algo from scheme=none runs only (seeds 100-102, apart from the suite's
#      seeds), the best seed-averaged mean return over all training episodes: tuning/<task>_<algo>.yaml;
#   2. ac_nn with those rates x none, pbrs, ahead, back x 10 seeds on MountainCar-v0, Acrobot-v1 and
#      CartPole-v1; ac_tabular (4 schemes) and soft_q (none, pbrs) x 10 seeds on FrozenLake 8x8;
#   3. Q-learning and SARSA (rate from scheme=none) x the six schemes x 10 seeds on FrozenLake 8x8;
#   4. with --with-sb3-defaults: Stable-Baselines3 A2C and PPO with their defaults x none, pbrs, back, and DQN
#      x none, pbrs, ahead, back, x 5 seeds on the three (the committed outputs/suite has them; left out
#      of the default run to keep it within 2 hours on 2 cores, docs/suite.md#results);
#   5. Stable-Baselines3 A2C and PPO tuned (the RL Zoo's hyperparameters, step budgets) x none, pbrs, back
#      x 5 seeds on the three and the paper's mountain car;
#   6. table.md / table.csv and a figure per task (python -m pba_bench.report.suite), the aggregate across
#      tasks (python -m pba_bench.report.aggregate), the MANIFEST; every sweep's run folders are then packed
#      into its runs.zip (scripts/write_manifest.py --pack; a resumed sweep unpacks its archive first).
# Budgets are each task's env.default_episodes (conf/env/<task>.yaml); evaluation episodes (greedy
# / mean action) every $every episodes below and after the last. Resumes if interrupted. Both cores.
# Never edit this file while it runs: bash reads it as it goes.
#   bash scripts/suite.sh                        # long-running
#   bash scripts/suite.sh --with-sb3-defaults    # as committed in outputs/suite
#   bash scripts/suite.sh --check-resume         # resume a copy of each committed sweep: each must launch 0 runs
set -euo pipefail
cd "$(dirname "$0")/.."
SB3_DEFAULTS=false
MODE=run
case "${1:-}" in
  "") ;;
  --with-sb3-defaults) SB3_DEFAULTS=true ;;
  --check-resume) MODE=--check-resume; SB3_DEFAULTS=true ;;  # every committed sweep, with the committed rates
  *) echo "scripts/suite.sh: unknown argument '$1' (allowed: none, --with-sb3-defaults, --check-resume)" >&2; exit 2 ;;
esac
OUT=${OUT:-outputs/suite}
start=$(date +%s)
L=hydra/launcher=parallel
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
tune() {  # tune NAME: tuning/NAME.yaml from the sweep tuning/NAME (with --check-resume the committed file is read)
  if [ "$MODE" != --check-resume ]; then
    python -m pba_bench.report.suite tune "$OUT/tuning/$1" --out "$OUT/tuning/$1.yaml"
  fi
}
# task : its neural algos' eval_every : eval_episodes
NEURAL="mountain_car_v0:30:10 acrobot:20:10 cartpole:40:10"

lr() {  # the tuned value of a key, from tuning/<task>_<algo>.yaml
  python -c "import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))[sys.argv[2]])" "$OUT/tuning/$1.yaml" "$2"
}

for spec in $NEURAL; do
  IFS=: read -r task every m <<< "$spec"
  sweep tuning/${task}_ac_nn env=$task algo=ac_nn scheme=none seed=100-102 algo.lr_actor=1e-4,3e-4,1e-3,3e-3 \
    algo.lr_critic=1e-3,3e-3 batch_size=12
  tune ${task}_ac_nn
  sweep $task/ac_nn env=$task algo=ac_nn scheme=none,pbrs,ahead,back seed=0-9 eval_every=$every eval_episodes=$m \
    algo.lr_actor=$(lr ${task}_ac_nn lr_actor) algo.lr_critic=$(lr ${task}_ac_nn lr_critic) batch_size=20
done

# FrozenLake 8x8 (tabular): its own rates for both tabular learners, and soft-Q's temperature alpha
# (how much its entropy bonus weighs against the lake's one reward of 1); 100 evaluation episodes a point.
sweep tuning/frozen_lake_8x8_ac_tabular env=frozen_lake_8x8 algo=ac_tabular scheme=none seed=100-102 \
  algo.lr_actor=0.05,0.2,0.5 algo.lr_critic=0.01,0.05,0.2
tune frozen_lake_8x8_ac_tabular
sweep tuning/frozen_lake_8x8_soft_q env=frozen_lake_8x8 algo=soft_q scheme=none seed=100-102 algo.lr=0.1,0.3 \
  algo.alpha=0.01,0.05,0.2
tune frozen_lake_8x8_soft_q
sweep frozen_lake_8x8/ac_tabular env=frozen_lake_8x8 algo=ac_tabular scheme=none,pbrs,ahead,back seed=0-9 \
  eval_every=300 eval_episodes=100 algo.lr_actor=$(lr frozen_lake_8x8_ac_tabular lr_actor) \
  algo.lr_critic=$(lr frozen_lake_8x8_ac_tabular lr_critic)
sweep frozen_lake_8x8/soft_q env=frozen_lake_8x8 algo=soft_q scheme=none,pbrs seed=0-9 eval_every=300 \
  eval_episodes=100 algo.lr=$(lr frozen_lake_8x8_soft_q lr) algo.alpha=$(lr frozen_lake_8x8_soft_q alpha)

# Q-learning and SARSA on FrozenLake 8x8: alpha from scheme=none, then all six schemes; DPBA and PIES
# take toward_goal's value for the action chosen as their advice reward R'(obs, action, next_obs).
for algo in q_learning sarsa; do
  sweep tuning/frozen_lake_8x8_$algo env=frozen_lake_8x8 algo=$algo scheme=none seed=100-102 algo.lr=0.03,0.1,0.3
  tune frozen_lake_8x8_$algo
  sweep frozen_lake_8x8/$algo env=frozen_lake_8x8 algo=$algo scheme=none,pbrs,ahead,back,dpba,pies seed=0-9 \
    eval_every=300 eval_episodes=100 algo.lr=$(lr frozen_lake_8x8_$algo lr) \
    scheme.advice_reward=pba_bench.suite.frozen_lake_8x8:toward_goal_advice
done

# Stable-Baselines3 with its defaults, on request (--with-sb3-defaults): what shaping does for an untuned
# learner; the tuned rows below are the suite's SB3 baselines. batch_size=5: one job per (algo, scheme), both
# workers busy. DQN takes look-ahead advice too (biased action selection).
if $SB3_DEFAULTS; then
  for spec in $NEURAL; do
    IFS=: read -r task every m <<< "$spec"
    sweep $task/sb3 env=$task algo=sb3_a2c,sb3_ppo scheme=none,pbrs,back seed=0-4 eval_every=$every \
      eval_episodes=$m batch_size=5
    sweep $task/sb3_dqn env=$task algo=sb3_dqn scheme=none,pbrs,ahead,back seed=0-4 eval_every=$every \
      eval_episodes=$m batch_size=5
  done
fi

# Stable-Baselines3 tuned: the RL Zoo's hyperparameters (algo.preset=zoo) x none, pbrs, back x 5 seeds, each
# ending with 20 deterministic evaluation episodes; the paper's mountain car (MountainCarContinuous-v0) joins
# as a fifth task. Step budgets: the Zoo's n_timesteps, except PPO on Acrobot and MountainCar-v0 and A2C on
# MountainCar-v0, cut from 1e6 to 2.5e5 to keep the suite within 2 hours (docs/suite.md#the-tuned-rows).
TUNED="cartpole:sb3_ppo:100000 cartpole:sb3_a2c:500000 acrobot:sb3_ppo:250000 acrobot:sb3_a2c:500000
       mountain_car_v0:sb3_ppo:250000 mountain_car_v0:sb3_a2c:250000 mountain_car:sb3_ppo:20000 mountain_car:sb3_a2c:100000"
for spec in $TUNED; do
  IFS=: read -r task algo steps <<< "$spec"
  sweep $task/${algo}_zoo env=$task algo=$algo algo.preset=zoo max_env_steps=$steps scheme=none,pbrs,back seed=0-4 \
    eval_episodes=20
done

if [ "$MODE" = --check-resume ]; then
  exit $status
fi
TASKS="$OUT/mountain_car_v0 $OUT/acrobot $OUT/cartpole $OUT/frozen_lake_8x8 $OUT/mountain_car"
python -m pba_bench.report.suite table $TASKS --out $OUT
python -m pba_bench.report.aggregate $TASKS --out $OUT  # IQM, P(scheme > none), performance profiles
# every sweep folder (tuning/* and <task>/<algo>: the ones with a multirun.yaml) packed into its own runs.zip
python scripts/write_manifest.py "$OUT" --wall-s $(( $(date +%s) - start )) --command "bash scripts/suite.sh${1:+ $1}" \
  --pack $(cd "$OUT" && for m in */*/multirun.yaml; do dirname "$m"; done)
echo "done in $(( $(date +%s) - start ))s"
