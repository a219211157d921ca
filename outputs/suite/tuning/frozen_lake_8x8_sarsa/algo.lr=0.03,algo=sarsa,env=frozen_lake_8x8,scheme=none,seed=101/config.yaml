record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: b8929330f8e626bb7d89cbd6e20156a9d92ee330658bac1eb2eea20dce7a29d9
  cpu: AMD EPYC
env:
  name: gym
  id: FrozenLake-v1
  kwargs:
    map_name: 8x8
  max_episode_steps: null
  reward_threshold: 0.7
  default_episodes: 3000
  converge_window: 100
  state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
  action_potential: pba_bench.suite.frozen_lake_8x8:toward_goal
  advice_reward: null
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
  action_potential: pba_bench.suite.frozen_lake_8x8:toward_goal
  lookback_start: zero
  advice_reward: null
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: sarsa
  lr: 0.03
  gamma: 0.99
  exploration: epsilon_greedy
  epsilon: 0.1
  epsilon_final: 0.0
  temperature: 1.0
  q_init: zero
seed: 101
episodes: 3000
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
eval_every: 0
eval_episodes: 10
