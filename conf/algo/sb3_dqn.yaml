# Stable-Baselines3 DQN (its defaults: Adam lr 1e-4, replay 1e6, target update every 10,000 steps) on
# the Gymnasium env wrapped by PotentialShaping (scheme=pbrs) or LookBackAdvice (scheme=back);
# scheme=ahead acts on Q + phi and learns the look-ahead target (trainers/sb3_advice.py).
# Discrete actions only. Needs the extra: pip install -e ".[sb3]".
defaults:
  - sb3_schema
  - _self_

name: sb3_dqn
gamma: 0.99          # the learner's discount and the shaping wrappers'
policy: MlpPolicy
preset: sb3          # sb3 (SB3's defaults) | zoo (the RL Zoo's entry for the env: docs/suite.md); needs .[zoo]
n_envs: 1            # envs in one DummyVecEnv, each with its own shaping wrapper
normalize: false     # VecNormalize over them (it sees the shaped reward): true | false | a mapping of its kwargs
hyperparams: {}      # more DQN arguments, e.g. +algo.hyperparams.learning_starts=1000
