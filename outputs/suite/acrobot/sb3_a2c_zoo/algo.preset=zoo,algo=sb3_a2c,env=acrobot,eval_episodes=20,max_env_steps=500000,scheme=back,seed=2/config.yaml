record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 8135788e96fd60074cd8a3c588815362c7843aa07053d11c4fc9b3366d8a0e43
  cpu: AMD EPYC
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
  advice_reward: null
scheme:
  name: back
  potential: pba_bench.suite.acrobot:torque_along_swing
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.suite.acrobot:tip_height
  action_potential: pba_bench.suite.acrobot:torque_along_swing
  lookback_start: zero
  advice_reward: null
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: sb3_a2c
  gamma: 0.99
  policy: MlpPolicy
  hyperparams:
    ent_coef: 0.0
  preset: zoo
  n_envs: 16
  normalize: true
seed: 2
episodes: 150
name: default
progress: true
task: train
resume: true
batch_size: 40
batch_spec: null
setting: paper_text
eval_every: 0
eval_episodes: 20
eval_every_steps: 0
save_policy: true
save_every: 0
logger: none
diagnostics: true
budget: episodes
max_env_steps: 500000
