record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 6c6d7025ab391998afe3ffef0f0a297ffc339d5093cffa09234344d60c8a6a7c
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
  name: sb3_dqn
  gamma: 0.99
  policy: MlpPolicy
  hyperparams:
    learning_rate: 0.0023
    batch_size: 64
    buffer_size: 100000
    learning_starts: 1000
    target_update_interval: 10
    train_freq: 256
    gradient_steps: 128
    exploration_fraction: 0.16
    exploration_final_eps: 0.04
    policy_kwargs: dict(net_arch=[256, 256])
  preset: zoo
  n_envs: 1
  normalize: false
seed: 4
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
budget: zoo
max_env_steps: 50000
