record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: e717e876c7c9eaaa5d63fcc4493144ad7d2b8439570496b243297bcf730312dd
  cpu: AMD EPYC
  modules: {}
env:
  name: puddle_jump
  p_jump: 0.2
  alias: false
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
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.paper_potentials:puddle_jump_pbrs
  action_potential: pba_bench.paper_potentials:puddle_jump_pba
  lookback_start: zero
  advice_reward: null
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: sarsa
  lr: 0.1
  gamma: 0.99
  exploration: boltzmann
  epsilon: 0.1
  epsilon_final: 0.0
  temperature: 1.0
  q_init: zero
seed: 5
episodes: 300
name: default
progress: true
task: wiewiora_equivalence
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
eval_every: 0
eval_episodes: 10
eval_every_steps: 0
save_policy: true
save_every: 0
logger: none
diagnostics: true
budget: episodes
max_env_steps: null
