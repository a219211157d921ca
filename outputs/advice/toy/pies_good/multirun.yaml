hydra:
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}_${task}_${env.name}_${scheme.name}_seed${seed}
  sweep:
    dir: outputs/advice/toy/pies_good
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
    - hydra.sweep.dir=outputs/advice/toy/pies_good
    - hydra.mode=MULTIRUN
    task:
    - env=advice_toy
    - algo=sarsa
    - algo.gamma=0.3
    - algo.epsilon=0.1
    - algo.epsilon_final=0
    - seed=0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33,34,35,36,37,38,39,40,41,42,43,44,45,46,47,48,49,50,51,52,53,54,55,56,57,58,59,60,61,62,63,64,65,66,67,68,69,70,71,72,73,74,75,76,77,78,79,80,81,82,83,84,85,86,87,88,89,90,91,92,93,94,95,96,97,98,99
    - batch_size=50
    - scheme=pies
    - scheme.advice_reward=pba_bench.examples.advice_grids:toy_good
    - algo.lr=0.05
    - scheme.advice_lr=0.2
    - scheme.xi_episodes=50
  job:
    name: cli
    chdir: null
    override_dirname: algo.epsilon=0.1,algo.epsilon_final=0,algo.gamma=0.3,algo.lr=0.05,algo=sarsa,env=advice_toy,scheme.advice_lr=0.2,scheme.advice_reward=pba_bench.examples.advice_grids:toy_good,scheme.xi_episodes=50,scheme=pies,seed=0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33,34,35,36,37,38,39,40,41,42,43,44,45,46,47,48,49,50,51,52,53,54,55,56,57,58,59,60,61,62,63,64,65,66,67,68,69,70,71,72,73,74,75,76,77,78,79,80,81,82,83,84,85,86,87,88,89,90,91,92,93,94,95,96,97,98,99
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
      scheme: pies
      env: advice_toy
      algo: sarsa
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
  id: pba_bench/AdviceToy-v0
  kwargs: {}
  max_episode_steps: null
  reward_threshold: 1.0
  default_episodes: 200
  converge_window: 20
  state_potential: pba_bench.examples.advice_grids:toy_closer
  action_potential: pba_bench.examples.advice_grids:toy_good_potential
  advice_reward: pba_bench.examples.advice_grids:toy_good
scheme:
  name: pies
  potential: null
  potential_kwargs: {}
  terminal_potential: 0.0
  state_potential: ${env.state_potential}
  action_potential: ${env.action_potential}
  lookback_start: zero
  advice_reward: pba_bench.examples.advice_grids:toy_good
  advice_lr: 0.2
  acts_on: q
  xi_episodes: 50
algo:
  name: sarsa
  lr: 0.05
  gamma: 0.3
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
batch_size: 50
batch_spec: null
setting: paper_text
eval_every: 0
eval_episodes: 10
