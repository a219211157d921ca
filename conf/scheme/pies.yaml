# PIES (Behboudian et al. 2020): Q learns the env reward alone, Phi learns -R' while xi > 0, actions
# follow Q - xi*Phi, xi falls linearly from 1 to 0 over scheme.xi_episodes episodes. algo=q_learning | sarsa.
defaults:
  - scheme_schema
  - _self_

name: pies
advice_reward: ${oc.select:env.advice_reward,null}  # R'(obs, action, next_obs) -> float, pkg.module:function
advice_lr: 0.1       # beta, the rate of Phi
xi_episodes: 100     # xi of episode k: max(0, 1 - k / xi_episodes)
