record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 4fb2b46c6ef29c6dd57ade702937d801118a7852a3b55be40a98ce1467ea1236
env:
  name: puddle_jump
  p_jump: 0.2
  alias: true
  max_episode_steps: 500
  default_episodes: 300
  converge_window: 10
  converge_fraction: 0.95
  puddle: block
  aliased_cell:
  - 8
  - 9
  goal_reward: 999.95
scheme:
  name: back
  potential: pba_bench.paper_potentials:puddle_jump_authors_pba
  potential_kwargs: {}
  terminal_potential: 20.0
  state_potential: pba_bench.paper_potentials:puddle_jump_authors_pbrs
  action_potential: pba_bench.paper_potentials:puddle_jump_authors_pba
  lookback_start: zero
algo:
  name: ac_tabular
  lr_actor: 0.2
  lr_critic: 0.001
  gamma: 1.0
  actor_update: softmax
seed: 18
episodes: 300
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
