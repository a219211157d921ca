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
  state_potential: ${env.state_potential}
  action_potential: ${env.action_potential}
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
seed: 100
episodes: ${env.default_episodes}
name: default
progress: true
task: train
resume: true
batch_size: 12
batch_spec: /work/wt/outputs/suite/tuning/mountain_car_v0_ac_nn/.batches/0000.json
setting: paper_text
eval_every: 0
eval_episodes: 10
