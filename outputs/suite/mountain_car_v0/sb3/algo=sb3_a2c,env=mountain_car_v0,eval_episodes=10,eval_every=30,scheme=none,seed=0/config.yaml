record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: e4a16c04e852c23ca52e606e51eef90d69c1709842aff78dfce559569b07bdbb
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
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.mountain_car_v0:energy
  action_potential: pba_bench.suite.mountain_car_v0:push_along_velocity
  lookback_start: zero
algo:
  name: sb3_a2c
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
seed: 0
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
