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
  state_potential: ${env.state_potential}
  action_potential: ${env.action_potential}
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
episodes: ${env.default_episodes}
name: default
progress: true
task: train
resume: true
batch_size: 20
batch_spec: /work/wt/outputs/suite/cartpole/ac_nn/.batches/0000.json
setting: paper_text
eval_every: 40
eval_episodes: 10
