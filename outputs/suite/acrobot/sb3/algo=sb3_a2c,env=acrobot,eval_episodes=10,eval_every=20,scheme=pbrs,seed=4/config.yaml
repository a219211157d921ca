record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 37568f8774bb7f7d2948475d867058c52028be36b64b6ec209d4fad7ec6c3de8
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
  name: sb3_a2c
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
seed: 4
episodes: 150
name: default
progress: true
task: train
resume: true
batch_size: 5
batch_spec: null
setting: paper_text
eval_every: 20
eval_episodes: 10
