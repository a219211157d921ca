#!/usr/bin/env bash
# The RL Zoo's tuned baselines against the numbers the Zoo publishes (docs/suite.md#tuned-baselines-the-rl-zoo):
# scheme=none, algo.preset=zoo, budget=zoo (each entry's n_timesteps), 5 seeds, A2C and PPO on CartPole-v1,
# Acrobot-v1, MountainCar-v0 and the paper's MountainCarContinuous-v0 (env=mountain_car), and DQN on the
# three discrete ones (the Zoo has no DQN entry for a Box action space); each run ends
# with 20 deterministic evaluation episodes on unshaped envs (VecNormalize frozen). Into outputs/zoo_check/,
# with table.md / table.csv (python -m pba_bench.report.zoo) and the MANIFEST (it records rl_zoo3's version).
# Resumes if interrupted. Both cores. Needs the zoo extra (in .[dev]).
#   bash scripts/zoo_check.sh        # measured: see the MANIFEST's wall time
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-outputs/zoo_check}
start=$(date +%s)
# One sweep per learner: algo.preset exists only in the SB3 learners' schema, and Hydra composes a
# sweep's own config before it picks a swept algo.
for algo in sb3_ppo sb3_a2c; do
  pba-bench -m hydra/launcher=parallel env=cartpole,acrobot,mountain_car_v0,mountain_car algo=$algo \
    algo.preset=zoo budget=zoo scheme=none seed=0-4 eval_episodes=20 hydra.sweep.dir=$OUT/$algo
done
pba-bench -m hydra/launcher=parallel env=cartpole,acrobot,mountain_car_v0 algo=sb3_dqn \
  algo.preset=zoo budget=zoo scheme=none seed=0-4 eval_episodes=20 hydra.sweep.dir=$OUT/sb3_dqn
python -m pba_bench.report.zoo $OUT/sb3_ppo $OUT/sb3_a2c $OUT/sb3_dqn --out $OUT/table
python scripts/write_manifest.py "$OUT" --wall-s $(( $(date +%s) - start )) --command "bash scripts/zoo_check.sh"
echo "done in $(( $(date +%s) - start ))s: $OUT/MANIFEST"
