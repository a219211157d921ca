# Any registered Gymnasium id: env=gym env.id=CartPole-v1 (or my_module:MyEnv-v0, imported first).
defaults:
  - gym_schema
  - _self_

name: gym
id: null                 # required: a Gymnasium id, e.g. CartPole-v1, FrozenLake-v1, my_module:MyEnv-v0
kwargs: {}               # keyword arguments of gymnasium.make, e.g. +env.kwargs.map_name=8x8
max_episode_steps: null  # null: the id's registered time limit
reward_threshold: null   # null: the id's registered threshold (kwargs never change it); none: converged is null
default_episodes: 200
converge_window: 100     # converged: the trailing-100 mean return reaches the threshold, and the mean from there on stays above it
state_potential: null    # no built-in potentials: set scheme.state_potential / scheme.action_potential
action_potential: null
advice_reward: null      # R'(obs, action, next_obs) -> float: scheme=dpba | pies default to it
