env:
  name: puddle_jump
  p_jump: 0.2
  alias: false
  max_episode_steps: 500
  u0: 0.0
  u1: 0.1
  advice_high: 0.15
  default_episodes: 300
  converge_window: 10
  converge_fraction: 0.95
scheme:
  name: none
  terminal_potential: 0.0
algo:
  name: ac_tabular
  lr_actor: 0.002
  lr_critic: 0.001
  gamma: 1.0
seed: 14
episodes: 300
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
