record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 4efc5c87499e1898ab8f7a26e26df352c8abbfa16ffa8c761c0a7fc679beca37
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
  name: back
  potential: pba_bench.suite.acrobot:torque_along_swing
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.acrobot:tip_height
  action_potential: pba_bench.suite.acrobot:torque_along_swing
  lookback_start: zero
algo:
  name: sb3_ppo
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
seed: 3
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
