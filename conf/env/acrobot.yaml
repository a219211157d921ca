# Suite task (issue 16, in progress): gymnasium's Acrobot-v1 with its default potentials.
defaults:
  - gym
  - _self_

id: Acrobot-v1
state_potential: pba_bench.suite.acrobot:tip_height
action_potential: pba_bench.suite.acrobot:torque_along_swing
