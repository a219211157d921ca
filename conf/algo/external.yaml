# Your own learner (pba_bench/trainers/external.py): pba-bench calls
# train(env, *, seed, episodes, gamma, **hyperparams) with the env made and shaped for the run, and
# checks the per-episode results it returns. E.g. algo.train=pba_bench.examples.reinforce:train
defaults:
  - external_schema
  - _self_

name: external
train: ???         # required: pkg.module:function, from the working folder or PYTHONPATH
gamma: 0.99        # the shaping wrappers' discount, handed to the learner as gamma=
hyperparams: {}    # the learner's keyword arguments, e.g. +algo.hyperparams.lr=0.01
