hydra:
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}_${task}_${env.name}_${scheme.name}_seed${seed}
  sweep:
    dir: outputs/zoo_check/sb3_dqn
    subdir: .batches/0000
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
    - hydra.sweep.subdir=.batches/0000
    task:
    - env=cartpole
    - algo=sb3_dqn
    - algo.preset=zoo
    - budget=zoo
    - scheme=none
    - seed=4
    - eval_episodes=20
    - batch_spec=/work/main/outputs/zoo_check/sb3_dqn/.batches/0000.json
  job:
    name: cli
    chdir: null
    override_dirname: algo.preset=zoo,algo=sb3_dqn,budget=zoo,env=cartpole,eval_episodes=20,scheme=none,seed=4
    id: cli_0
    num: 0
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
    output_dir: /work/main/outputs/zoo_check/sb3_dqn/.batches/0000
    choices:
      experiment: null
      setting: paper_text
      scheme: none
      env: cartpole
      algo: sb3_dqn
      setting@_global_: paper_text/cartpole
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
