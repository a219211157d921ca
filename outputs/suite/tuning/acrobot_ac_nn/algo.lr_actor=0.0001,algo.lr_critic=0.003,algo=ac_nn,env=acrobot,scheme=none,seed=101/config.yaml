record:
  numerics_version: 2
  package_version: 0.2.0
  config_sha256: 272fb71b7dc6c88e376fd09906e472d4557429ddf99fdbcfd277a3814eaefec4
env:
  name: gym
  id: Acrobot-v1
  kwargs: {}
  max_episode_steps: null
  reward_threshold: null
  default_episodes: 150
  converge_window: 100
  state_potential: pba_bench.suite.acrobot:tip_height
  action_potential: pba_bench.suite.acrobot:torque_along_swing
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.acrobot:tip_height
  action_potential: pba_bench.suite.acrobot:torque_along_swing
  lookback_start: zero
algo:
  name: ac_nn
  lr_actor: 0.0001
  lr_critic: 0.003
  gamma: 0.99
  hidden:
  - 64
  - 64
  dtype: float32
seed: 101
episodes: 150
name: default
progress: true
task: train
resume: true
batch_size: 12
batch_spec: null
setting: paper_text
eval_every: 0
eval_episodes: 10
