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
  name: ahead
  potential: pba_bench.suite.cartpole:push_under_the_lean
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
seed: 2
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
