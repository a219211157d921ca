record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 94124cc579afbabad6131218d098167a799915c4eb683ce5f18d6f4f6b0a615c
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
  name: pbrs
  potential: pba_bench.suite.mountain_car_v0:energy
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
  name: sb3_ppo
  gamma: 0.99
  policy: MlpPolicy
  hyperparams:
    n_steps: 16
    gae_lambda: 0.98
    n_epochs: 4
    ent_coef: 0.0
  preset: zoo
  n_envs: 16
  normalize: true
seed: 2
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
