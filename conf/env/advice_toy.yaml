# Behboudian et al.'s 2x2 toy (pba_bench.examples.advice_grids): start bottom-left, goal top-right (+1)
# behind an inner wall from the bottom-right; 100-step limit; their gamma 0.3 and 200 episodes.
defaults:
  - gym
  - override /algo@_global_.algo: sarsa  # the learner this env defaults to; algo= on the command line wins
  - _self_

id: pba_bench/AdviceToy-v0
reward_threshold: 1.0       # every episode reaches the goal (converged: the last 20 episodes all do)
converge_window: 20
state_potential: pba_bench.examples.advice_grids:toy_closer   # for pbrs, and Q0 = Phi(s)
action_potential: pba_bench.examples.advice_grids:toy_good_potential   # for ahead / back, and Q0 = phi(s, a)
advice_reward: pba_bench.examples.advice_grids:toy_good   # toy_bad: the bad advice
default_episodes: 200
