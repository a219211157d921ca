record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 55d6640b7237a6d946c3c75b1d74b8de5e8e0b582284e52d7f97454da85c7a70
  cpu: AMD EPYC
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
  advice_reward: null
scheme:
  name: pbrs
  potential: pba_bench.suite.cartpole:upright
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.cartpole:upright
  action_potential: pba_bench.suite.cartpole:push_under_the_lean
  lookback_start: zero
  advice_reward: null
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: sb3_dqn
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
seed: 2
episodes: 400
name: default
progress: true
task: train
resume: true
batch_size: 5
batch_spec: null
setting: paper_text
eval_every: 40
eval_episodes: 10
