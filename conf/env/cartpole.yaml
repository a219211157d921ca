# Suite task (issue 16, in progress): gymnasium's CartPole-v1 with its default potentials.
defaults:
  - gym
  - _self_

id: CartPole-v1
state_potential: pba_bench.suite.cartpole:upright
action_potential: pba_bench.suite.cartpole:push_under_the_lean
