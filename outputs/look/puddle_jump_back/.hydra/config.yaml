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
  name: back
  potential: ${scheme.action_potential}
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: ${env.state_potential}
  action_potential: ${env.action_potential}
  lookback_start: zero
  advice_reward: null
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: ac_tabular
  lr_actor: 0.2
  lr_critic: 0.001
  gamma: 1.0
  actor_update: softmax
seed: 0
episodes: 1000
name: default
progress: false
task: train
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
eval_every: 0
eval_episodes: 10
save_policy: true
save_every: 0
logger: none
