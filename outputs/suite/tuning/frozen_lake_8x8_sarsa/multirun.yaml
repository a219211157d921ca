hydra:
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}_${task}_${env.name}_${scheme.name}_seed${seed}
  sweep:
    dir: outputs/suite/tuning/frozen_lake_8x8_sarsa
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
    - hydra.sweep.dir=outputs/suite/tuning/frozen_lake_8x8_sarsa
    - hydra.mode=MULTIRUN
    task:
    - env=frozen_lake_8x8
    - algo=sarsa
    - scheme=none
    - seed=100,101,102
    - algo.lr=0.03,0.1,0.3
  job:
    name: cli
    chdir: null
    override_dirname: algo.lr=0.03,0.1,0.3,algo=sarsa,env=frozen_lake_8x8,scheme=none,seed=100,101,102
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
      env: frozen_lake_8x8
      algo: sarsa
      setting@_global_: paper_text/frozen_lake_8x8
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
  name: gym
  id: FrozenLake-v1
  kwargs:
    map_name: 8x8
  max_episode_steps: null
  reward_threshold: 0.7
  default_episodes: 3000
  converge_window: 100
  state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
  action_potential: pba_bench.suite.frozen_lake_8x8:toward_goal
  advice_reward: null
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
  name: sarsa
  lr: 0.1
  gamma: 0.99
  exploration: epsilon_greedy
  epsilon: 0.1
  epsilon_final: 0.0
  temperature: 1.0
  q_init: zero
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
eval_episodes: 10
eval_every_steps: 0
save_policy: true
save_every: 0
logger: none
diagnostics: true
budget: episodes
max_env_steps: null
