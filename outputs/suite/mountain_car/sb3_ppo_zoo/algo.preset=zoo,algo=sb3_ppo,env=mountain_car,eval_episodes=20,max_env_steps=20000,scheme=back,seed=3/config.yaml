record:
  numerics_version: 1
  package_version: 0.2.0
  config_sha256: 7cd26c1e3162d395ba45d44069343881eebb1ab5959d1423fb0e0e5dd6fac3e0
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
  name: sb3_ppo
  gamma: 0.9999
  policy: MlpPolicy
  hyperparams:
    batch_size: 256
    n_steps: 8
    learning_rate: 7.77e-05
    ent_coef: 0.00429
    clip_range: 0.1
    n_epochs: 10
    gae_lambda: 0.9
    max_grad_norm: 5
    vf_coef: 0.19
    use_sde: true
    policy_kwargs: dict(log_std_init=-3.29, ortho_init=False)
  preset: zoo
  n_envs: 1
  normalize: true
seed: 3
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
max_env_steps: 20000
