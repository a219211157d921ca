env:
  name: puddle_jump
  p_jump: 0.2
  alias: true
  max_episode_steps: 500
  u0: 0.0
  u1: 0.1
  advice_high: 0.15
  default_episodes: 300
  converge_window: 10
  converge_fraction: 0.95
scheme:
  name: pbrs
  terminal_potential: 0.0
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
