# Suite task (issue 16, in progress): gymnasium's FrozenLake-v1 (8x8, slippery) with its default potentials.
defaults:
  - gym
  - _self_

id: FrozenLake-v1
kwargs: {map_name: "8x8"}
reward_threshold: 0.7  # registered for 4x4 only (kwargs never change it); J* within 200 steps is 0.913
state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
action_potential: null
