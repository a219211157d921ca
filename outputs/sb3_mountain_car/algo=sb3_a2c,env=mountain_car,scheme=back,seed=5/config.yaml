env:
  name: mountain_car
  action_cost: 0.1
  max_episode_steps: 999
  default_episodes: 250
  converge_window: 10
  converge_min_successes: 8
scheme:
  name: back
  potential: pba_bench.paper_potentials:mountain_car_pba
  potential_kwargs: {}
  terminal_potential: 0.0
algo:
  name: sb3_a2c
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
seed: 5
episodes: 250
name: default
progress: true
task: train
resume: true
batch_size: 5
batch_spec: null
