record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: ad61bde10e6fe293ee48f0dd71e48fe6ef4d5c0453d57cd02012c1a56b48d289
env:
  name: puddle_jump
  p_jump: 0.2
  alias: true
  max_episode_steps: 1001
  default_episodes: 300
  converge_window: 10
  converge_fraction: 0.95
  puddle: restart
  aliased_cell:
  - 9
  - 8
  goal_reward: 1000.0
scheme:
  name: pbrs
  potential: pba_bench.paper_potentials:puddle_jump_authors_pbrs
  potential_kwargs: {}
  terminal_potential: 20.0
  state_potential: pba_bench.paper_potentials:puddle_jump_authors_pbrs
  action_potential: pba_bench.paper_potentials:puddle_jump_authors_pba
  lookback_start: start_up
algo:
  name: ac_tabular
  lr_actor: 0.001
  lr_critic: 0.001
  gamma: 1.0
  actor_update: taken_action
seed: 18
episodes: 300
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: authors_code
