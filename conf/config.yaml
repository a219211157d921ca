# pba-bench: one run = env x scheme x algo x seed. `pba-bench` alone trains look-back PBA on the
# puddle-jump gridworld for seed 0. Sweep with -m, e.g. `pba-bench -m scheme=none,pbrs,ahead,back seed=0-9`.
defaults:
  - pba_config_schema
  - algo: ac_tabular
  - env: puddle_jump
  - scheme: back
  - _self_
  - setting: paper_text  # paper_text | authors_code: the authors' notebook's gridworld settings, see conf/setting/
  - optional setting@_global_: ${setting}/${env}  # its file for this env: conf/setting/<setting>/<env>.yaml
  - experiment: null   # experiment=soft_q_equivalence | exact: a whole experiment, see conf/experiment/
  - override hydra/sweeper: pba
  - override hydra/job_logging: stdout

seed: 0
episodes: ${env.default_episodes}  # per-env default: 300 for the gridworld
name: default                      # the sweep's identity: outputs/sweeps/${name}
progress: true                     # progress bar for a single run
task: train                        # what a job does; experiments set it
resume: true                       # -m skips complete runs; false retrains every run in place
batch_size: 40                     # -m packs up to this many compatible runs into one job (1: no packing)
eval_every: 0                      # > 0: evaluation episodes (greedy / mean action) every this many episodes, eval.csv
eval_episodes: 10                  # episodes per evaluation point
eval_every_steps: 0                # > 0 (SB3 learners): an evaluation point every this many env steps too
save_policy: true                  # the final policy beside the record (policy.npz / model.zip), for pba-bench-eval
save_every: 0                      # > 0: policy snapshots every this many episodes (snapshots/<episode>/)
logger: none                       # none | tensorboard: per-episode curve and diagnostics scalars (TensorBoard)
diagnostics: true                  # diagnostics.csv: per-episode mean |TD error|, value, entropy, |F|, gradient norms
budget: episodes                   # episodes | zoo (the RL Zoo entry's n_timesteps, with algo.preset=zoo)
max_env_steps: null                # a step budget (SB3 learners): env steps summed over algo.n_envs, not episodes

hydra:
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}_${task}_${env.name}_${scheme.name}_seed${seed}
  sweep:
    dir: outputs/sweeps/${name}
    subdir: ${hydra.job.override_dirname}
  job:
    config:
      override_dirname:  # exclude_keys: sweep.NON_RESULT_KEYS, in its order (tests/test_config_defaults.py)
        exclude_keys: [name, progress, resume, batch_size, batch_spec, save_policy, save_every, logger, diagnostics]
