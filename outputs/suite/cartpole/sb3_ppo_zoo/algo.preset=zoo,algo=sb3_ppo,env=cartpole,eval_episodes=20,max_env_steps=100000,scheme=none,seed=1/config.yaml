record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 04662b4b96435a8b58b6b66b14bc3d66bbbf12f123bf170f5908292ef611db1a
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
  name: none
  potential: null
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
  name: sb3_ppo
  gamma: 0.98
  policy: MlpPolicy
  hyperparams:
    n_steps: 32
    batch_size: 256
    gae_lambda: 0.8
    n_epochs: 20
    ent_coef: 0.0
    learning_rate: lin_0.001
    clip_range: lin_0.2
  preset: zoo
  n_envs: 8
  normalize: false
seed: 1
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
max_env_steps: 100000
