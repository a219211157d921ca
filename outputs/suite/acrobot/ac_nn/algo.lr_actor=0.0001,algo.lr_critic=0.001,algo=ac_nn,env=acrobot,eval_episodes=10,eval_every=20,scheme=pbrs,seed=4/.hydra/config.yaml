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
  name: pbrs
  potential: pba_bench.suite.acrobot:tip_height
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.acrobot:tip_height
  action_potential: pba_bench.suite.acrobot:torque_along_swing
  lookback_start: zero
algo:
  name: ac_nn
  lr_actor: 0.0001
  lr_critic: 0.001
  gamma: 0.99
  hidden:
  - 64
  - 64
  dtype: float32
seed: 4
episodes: 150
name: default
progress: true
task: train
resume: true
batch_size: 20
batch_spec: null
setting: paper_text
eval_every: 20
eval_episodes: 10
