# Suite task (issue 16, in progress): gymnasium's MountainCar-v0 with its default potentials.
defaults:
  - gym
  - _self_

id: MountainCar-v0
state_potential: pba_bench.suite.mountain_car_v0:energy
action_potential: pba_bench.suite.mountain_car_v0:push_along_velocity
