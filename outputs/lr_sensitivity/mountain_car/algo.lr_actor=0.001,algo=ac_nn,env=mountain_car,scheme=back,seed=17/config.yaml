env:
  name: mountain_car
  action_cost: 0.1
  max_episode_steps: 999
  default_episodes: 250
  converge_window: 10
  converge_min_successes: 8
scheme:
  name: back
  terminal_potential: 0.0
algo:
  name: ac_nn
  lr_actor: 0.001
  lr_critic: 0.00056
  gamma: 0.99
  hidden:
  - 64
  - 64
  dtype: float32
seed: 17
episodes: 250
name: default
progress: true
task: train
resume: true
batch_size: 120
batch_spec: null
