record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 5f1f7c46fe221e419b00ba6b1ca3eeb14482498f0a59c3b173f0389c393fa7fe
  cpu: AMD EPYC
env:
  name: mountain_car
  action_cost: 0.1
  max_episode_steps: 999
  default_episodes: 250
  converge_window: 10
  converge_min_successes: 8
  state_potential: pba_bench.paper_potentials:mountain_car_pbrs
  action_potential: pba_bench.paper_potentials:mountain_car_pba
scheme:
  name: back
  potential: pba_bench.paper_potentials:mountain_car_pba
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: pba_bench.paper_potentials:mountain_car_pbrs
  action_potential: pba_bench.paper_potentials:mountain_car_pba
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
    n_steps: 100
    ent_coef: 0.0
    use_sde: true
    sde_sample_freq: 16
    policy_kwargs: dict(log_std_init=0.0, ortho_init=False)
  preset: zoo
  n_envs: 4
  normalize: true
seed: 4
episodes: 250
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
max_env_steps: 100000
