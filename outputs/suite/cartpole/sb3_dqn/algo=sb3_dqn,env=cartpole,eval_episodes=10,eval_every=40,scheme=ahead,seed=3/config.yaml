record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: d1711368a84bf0b17830e8a490376c14947da654eb51c2323fd8aaf5c3fef389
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
  name: ahead
  potential: pba_bench.suite.cartpole:push_under_the_lean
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
seed: 3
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
