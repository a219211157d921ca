# Suite task (scripts/suite.sh): gymnasium's Acrobot-v1 with its default potentials.
# Threshold -100 (registered): -1 per step, 500-step limit; 150 episodes is <= 75,000 env steps.
defaults:
  - gym
  - override /algo@_global_.algo: ac_nn  # the learner this env defaults to; algo= on the command line wins
  - _self_

id: Acrobot-v1
state_potential: pba_bench.suite.acrobot:tip_height
action_potential: pba_bench.suite.acrobot:torque_along_swing
default_episodes: 150  # the suite's budget for this task
