# Stable-Baselines3 PPO (its defaults: n_steps 2048, Adam lr 3e-4) on the Gymnasium env wrapped by
# PotentialShaping (scheme=pbrs) or LookBackAdvice (scheme=back). Needs the extra: pip install -e ".[sb3]".
defaults:
  - sb3_schema
  - _self_

name: sb3_ppo
gamma: 0.99          # the learner's discount and the shaping wrappers'
policy: MlpPolicy
preset: sb3          # sb3 (SB3's defaults) | zoo (the RL Zoo's entry for the env: docs/suite.md); needs .[zoo]
n_envs: 1            # envs in one DummyVecEnv, each with its own shaping wrapper
normalize: false     # VecNormalize over them (it sees the shaped reward): true | false | a mapping of its kwargs
hyperparams: {}      # more PPO arguments, e.g. +algo.hyperparams.learning_rate=1e-3
