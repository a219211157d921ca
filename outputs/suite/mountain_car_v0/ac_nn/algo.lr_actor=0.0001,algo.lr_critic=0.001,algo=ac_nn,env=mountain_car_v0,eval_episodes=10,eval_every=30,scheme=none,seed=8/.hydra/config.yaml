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
  name: ac_nn
  lr_actor: 0.0001
  lr_critic: 0.001
  gamma: 0.99
  hidden:
  - 64
  - 64
  dtype: float32
seed: 8
episodes: 200
name: default
progress: true
task: train
resume: true
batch_size: 20
batch_spec: null
setting: paper_text
eval_every: 30
eval_episodes: 10
