record:
  numerics_version: 2
  package_version: 0.2.0
  config_sha256: b95dfed49cb1d3082e6dd60be11ad430cf696617ad3faaeee020b822f05f6699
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
  lr_actor: 1.0e-05
  lr_critic: 0.00056
  gamma: 0.99
  hidden:
  - 64
  - 64
  dtype: float32
seed: 18
episodes: 250
name: default
progress: true
task: train
resume: true
batch_size: 120
batch_spec: null
setting: paper_text
