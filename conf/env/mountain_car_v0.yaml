# Suite task (scripts/suite.sh): gymnasium's MountainCar-v0 with its default potentials.
# Threshold -110 (registered): -1 per step, 200-step limit; 200 episodes is <= 40,000 env steps.
defaults:
  - gym
  - override /algo@_global_.algo: ac_nn  # the learner this env defaults to; algo= on the command line wins
  - _self_

id: MountainCar-v0
state_potential: pba_bench.suite.mountain_car_v0:energy
action_potential: pba_bench.suite.mountain_car_v0:push_along_velocity
default_episodes: 200  # the suite's budget for this task
