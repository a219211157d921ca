record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: f1ab57dd790ab80b370d708e886272968bf77a3cfc1795db47b2e41bb6c807a8
  cpu: AMD EPYC
env:
  name: gym
  id: MountainCar-v0
  kwargs: {}
  max_episode_steps: null
  reward_threshold: null
  default_episodes: 200
  converge_window: 100
  state_potential: pba_bench.suite.mountain_car_v0:energy
  action_potential: pba_bench.suite.mountain_car_v0:push_along_velocity
  advice_reward: null
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.mountain_car_v0:energy
  action_potential: pba_bench.suite.mountain_car_v0:push_along_velocity
  lookback_start: zero
  advice_reward: null
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: sb3_dqn
  gamma: 0.98
  policy: MlpPolicy
  hyperparams:
    learning_rate: 0.004
    batch_size: 128
    buffer_size: 10000
    learning_starts: 1000
    target_update_interval: 600
    train_freq: 16
    gradient_steps: 8
    exploration_fraction: 0.2
    exploration_final_eps: 0.07
    policy_kwargs: dict(net_arch=[256, 256])
  preset: zoo
  n_envs: 1
  normalize: false
seed: 0
episodes: 200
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
max_env_steps: 120000
