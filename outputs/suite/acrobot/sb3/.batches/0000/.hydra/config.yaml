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
  state_potential: ${env.state_potential}
  action_potential: ${env.action_potential}
  lookback_start: zero
algo:
  name: sb3_a2c
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
seed: 0
episodes: ${env.default_episodes}
name: default
progress: true
task: train
resume: true
batch_size: 5
batch_spec: /work/wt/outputs/suite/acrobot/sb3/.batches/0000.json
setting: paper_text
eval_every: 20
eval_episodes: 10
