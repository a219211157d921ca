# Suite task (scripts/suite.sh): gymnasium's CartPole-v1 with its default potentials.
# Threshold 475 (registered): +1 per step, 500-step limit; 400 episodes is <= 200,000 env steps.
defaults:
  - gym
  - override /algo@_global_.algo: ac_nn  # the learner this env defaults to; algo= on the command line wins
  - _self_

id: CartPole-v1
state_potential: pba_bench.suite.cartpole:upright
action_potential: pba_bench.suite.cartpole:push_under_the_lean
default_episodes: 400  # the suite's budget for this task
