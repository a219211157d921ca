env:
  name: puddle_jump
  p_jump: 1.0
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
  state_potential: pba_bench.paper_potentials:puddle_jump_pbrs
  action_potential: pba_bench.paper_potentials:puddle_jump_pba
scheme:
  name: pbrs
  potential: pba_bench.paper_potentials:puddle_jump_pbrs
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.paper_potentials:puddle_jump_pbrs
  action_potential: pba_bench.paper_potentials:puddle_jump_pba
  lookback_start: zero
algo:
  name: ac_tabular
  lr_actor: 0.2
  lr_critic: 0.001
  gamma: 1.0
  actor_update: softmax
seed: 27
episodes: 300
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
