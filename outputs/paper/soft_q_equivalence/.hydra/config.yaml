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
  state_potential: pba_bench.paper_potentials:puddle_jump_pbrs
  action_potential: pba_bench.paper_potentials:puddle_jump_pba
scheme:
  name: pbrs
  potential: ${scheme.state_potential}
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: ${env.state_potential}
  action_potential: ${env.action_potential}
  lookback_start: zero
algo:
  name: soft_q
  alpha: 1.0
  gamma: 0.99
  lr: 0.1
  q_init: zero
seed: 0
episodes: ${env.default_episodes}
name: default
progress: true
task: soft_q_equivalence
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
