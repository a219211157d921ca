hydra:
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}_${task}_${env.name}_${scheme.name}_seed${seed}
  sweep:
    dir: outputs/zoo_check/sb3_dqn
    subdir: ${hydra.job.override_dirname}
  launcher:
    _target_: hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher
    n_jobs: -1
    backend: null
    prefer: processes
    require: null
    verbose: 0
    timeout: null
    pre_dispatch: 2*n_jobs
    batch_size: auto
    temp_folder: null
    max_nbytes: null
    mmap_mode: r
  sweeper:
    _target_: hydra_plugins.pba_bench_sweeper.pba_sweeper.PbaSweeper
    max_batch_size: null
    params: null
  help:
    app_name: ${hydra.job.name}
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: '${hydra.help.header}

      == Configuration groups ==

      Compose your configuration from those groups (group=option)


      $APP_CONFIG_GROUPS


      == Config ==

      Override anything in the config (foo.bar=value)


      $CONFIG


      ${hydra.help.footer}

      '
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '%(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    disable_existing_loggers: false
  env: {}
  mode: MULTIRUN
  searchpath: []
  callbacks:
    report:
      _target_: pba_bench.report.callback.ReportCallback
  output_subdir: .hydra
  overrides:
    hydra:
    - hydra/launcher=parallel
    - hydra.sweep.dir=outputs/zoo_check/sb3_dqn
    - hydra.mode=MULTIRUN
    task:
    - env=cartpole,acrobot,mountain_car_v0
    - algo=sb3_dqn
    - algo.preset=zoo
    - budget=zoo
    - scheme=none
    - seed=0,1,2,3,4
    - eval_episodes=20
  job:
    name: cli
    chdir: null
    override_dirname: algo.preset=zoo,algo=sb3_dqn,budget=zoo,env=cartpole,acrobot,mountain_car_v0,eval_episodes=20,scheme=none,seed=0,1,2,3,4
    id: ???
    num: ???
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys:
        - name
        - progress
        - resume
        - batch_size
        - batch_spec
        - save_policy
        - save_every
        - logger
        - diagnostics
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/main
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /work/main/pba_bench/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: ???
    choices:
      experiment: null
      setting: paper_text
      scheme: none
      env: puddle_jump
      algo: sb3_dqn
      setting@_global_: paper_text/puddle_jump
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: stdout
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: pba
      hydra/launcher: parallel
      hydra/output: default
  verbose: false
env:
  name: puddle_jump
  p_jump: 0.2
  alias: true
  max_episode_steps: 500
  default_episodes: 300
  converge_window: 10
  converge_fraction: 0.95
  puddle: block
  aliased_cell:
  - 8
  - 9
  goal_reward: 999.95
  state_potential: pba_bench.paper_potentials:puddle_jump_pbrs
  action_potential: pba_bench.paper_potentials:puddle_jump_pba
scheme:
  name: none
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: ${env.state_potential}
  action_potential: ${env.action_potential}
  lookback_start: zero
  advice_reward: null
  advice_lr: 0.1
  acts_on: q
  xi_episodes: 100
algo:
  name: sb3_dqn
  gamma: 0.99
  policy: MlpPolicy
  hyperparams: {}
  preset: zoo
  n_envs: 1
  normalize: false
seed: 0
episodes: ${env.default_episodes}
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
budget: zoo
max_env_steps: null
