record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: a330060b126313fd7e158829722bb1fe2ca2c691c84f18208753a9a0acb01cb4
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
  name: none
  potential: null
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
seed: 6
episodes: 300
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: authors_code
