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
  name: dpba
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
  action_potential: pba_bench.suite.frozen_lake_8x8:toward_goal
  lookback_start: zero
  advice_reward: pba_bench.suite.frozen_lake_8x8:toward_goal_advice
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: sarsa
  lr: 0.3
  gamma: 0.99
  exploration: epsilon_greedy
  epsilon: 0.1
  epsilon_final: 0.0
  temperature: 1.0
  q_init: zero
seed: 8
episodes: 3000
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
eval_every: 300
eval_episodes: 100
