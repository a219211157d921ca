record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 0365abdda609d183c7b274132d6ac841e38a0db9d440d9a5c143e17df3ba3a85
  cpu: AMD EPYC
env:
  name: gym
  id: Acrobot-v1
  kwargs: {}
  max_episode_steps: null
  reward_threshold: null
  default_episodes: 150
  converge_window: 100
  state_potential: pba_bench.suite.acrobot:tip_height
  action_potential: pba_bench.suite.acrobot:torque_along_swing
  advice_reward: null
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.acrobot:tip_height
  action_potential: pba_bench.suite.acrobot:torque_along_swing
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
    learning_rate: 0.00063
    batch_size: 128
    buffer_size: 50000
    learning_starts: 0
    target_update_interval: 250
    train_freq: 4
    gradient_steps: -1
    exploration_fraction: 0.12
    exploration_final_eps: 0.1
    policy_kwargs: dict(net_arch=[256, 256])
  preset: zoo
  n_envs: 1
  normalize: false
seed: 1
episodes: 150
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
max_env_steps: 100000
