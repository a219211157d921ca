# Suite task (scripts/suite.sh): gymnasium's FrozenLake-v1 (8x8, slippery) with its default potentials.
# Threshold 0.7 (set below): reward 1 at the goal, 200-step limit.
defaults:
  - gym
  - override /algo@_global_.algo: ac_tabular  # the learner this env defaults to; algo= on the command line wins
  - _self_

id: FrozenLake-v1
kwargs: {map_name: "8x8"}
reward_threshold: 0.7  # registered for 4x4 only (kwargs never change it); J* within 200 steps is 0.913
state_potential: pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8
action_potential: pba_bench.suite.frozen_lake_8x8:toward_goal
default_episodes: 3000  # the suite's budget for this task
