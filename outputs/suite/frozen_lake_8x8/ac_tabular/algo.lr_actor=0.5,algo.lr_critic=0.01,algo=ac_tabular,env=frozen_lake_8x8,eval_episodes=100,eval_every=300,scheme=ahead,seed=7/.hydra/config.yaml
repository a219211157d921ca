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
  name: ahead
  potential: pba_bench.suite.frozen_lake_8x8:toward_goal
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
  action_potential: pba_bench.suite.frozen_lake_8x8:toward_goal
  lookback_start: zero
algo:
  name: ac_tabular
  lr_actor: 0.5
  lr_critic: 0.01
  gamma: 1.0
  actor_update: softmax
seed: 7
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
