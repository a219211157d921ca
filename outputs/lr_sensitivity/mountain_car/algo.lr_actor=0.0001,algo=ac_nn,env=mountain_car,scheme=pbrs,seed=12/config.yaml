record:
  numerics_version: 2
  package_version: 0.2.0
  config_sha256: 2a1d39cb79bbe7720db67ae659aae4f8176492a0f2365d3453c860a04c7d01b1
env:
  name: mountain_car
  action_cost: 0.1
  max_episode_steps: 999
  default_episodes: 250
  converge_window: 10
  converge_min_successes: 8
  state_potential: pba_bench.paper_potentials:mountain_car_pbrs
  action_potential: pba_bench.paper_potentials:mountain_car_pba
scheme:
  name: pbrs
  potential: pba_bench.paper_potentials:mountain_car_pbrs
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.paper_potentials:mountain_car_pbrs
  action_potential: pba_bench.paper_potentials:mountain_car_pba
  lookback_start: zero
algo:
  name: ac_nn
  lr_actor: 0.0001
  lr_critic: 0.00056
  gamma: 0.99
  hidden:
  - 64
  - 64
  dtype: float32
seed: 12
episodes: 250
name: default
progress: true
task: train
resume: true
batch_size: 120
batch_spec: null
setting: paper_text
