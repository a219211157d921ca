record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: e14f61435e32b6dcb93f3c64f4faf28f05451379d1f066bb22f9e10a3585076f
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
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
  action_potential: pba_bench.suite.frozen_lake_8x8:toward_goal
  lookback_start: zero
algo:
  name: soft_q
  alpha: 0.01
  gamma: 0.99
  lr: 0.3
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
