record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 75e7e3d44664bbd8168b3ef775991b8594a91694fc8c8fb0071d1c8802851d33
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
  name: sb3_dqn
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
seed: 2
episodes: 200
name: default
progress: true
task: train
resume: true
batch_size: 5
batch_spec: null
setting: paper_text
eval_every: 30
eval_episodes: 10
