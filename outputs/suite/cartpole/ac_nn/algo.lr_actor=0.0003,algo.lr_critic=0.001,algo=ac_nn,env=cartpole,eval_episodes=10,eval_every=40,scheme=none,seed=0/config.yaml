record:
  numerics_version: 2
  package_version: 0.2.0
  config_sha256: d7ac43f0d6d909e0250a969f37b50c433dfc53071ed18c61569cb214668be857
env:
  name: gym
  id: CartPole-v1
  kwargs: {}
  max_episode_steps: null
  reward_threshold: null
  default_episodes: 400
  converge_window: 100
  state_potential: pba_bench.suite.cartpole:upright
  action_potential: pba_bench.suite.cartpole:push_under_the_lean
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.cartpole:upright
  action_potential: pba_bench.suite.cartpole:push_under_the_lean
  lookback_start: zero
algo:
  name: ac_nn
  lr_actor: 0.0003
  lr_critic: 0.001
  gamma: 0.99
  hidden:
  - 64
  - 64
  dtype: float32
seed: 0
episodes: 400
name: default
progress: true
task: train
resume: true
batch_size: 20
batch_spec: null
setting: paper_text
eval_every: 40
eval_episodes: 10
