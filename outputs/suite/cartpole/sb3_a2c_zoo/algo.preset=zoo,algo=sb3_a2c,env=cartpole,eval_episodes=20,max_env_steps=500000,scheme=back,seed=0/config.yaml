record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 511606a9d81d057181b08441484583dd5d4a7fa3852e6a2714d68d06ce26485e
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
  name: back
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
  name: sb3_a2c
  gamma: 0.99
  policy: MlpPolicy
  hyperparams:
    ent_coef: 0.0
  preset: zoo
  n_envs: 8
  normalize: false
seed: 0
episodes: 400
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
eval_every: 0
eval_episodes: 20
eval_every_steps: 0
save_policy: true
save_every: 0
logger: none
diagnostics: true
budget: episodes
max_env_steps: 500000
