record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 18ccd54175d30af30a92942bf6db19e7efd532defc71e01e1ce509c52599e288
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
  name: back
  potential: pba_bench.suite.mountain_car_v0:push_along_velocity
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
  name: sb3_a2c
  gamma: 0.99
  policy: MlpPolicy
  hyperparams:
    ent_coef: 0.0
  preset: zoo
  n_envs: 16
  normalize: true
seed: 3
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
budget: episodes
max_env_steps: 250000
