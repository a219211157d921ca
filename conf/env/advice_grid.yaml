# Behboudian et al.'s 20x20 gridworld (pba_bench.examples.advice_grids): start (1,1), goal (20,20) with
# +100, 10,000-step limit; 400 episodes as theirs.
defaults:
  - gym
  - override /algo@_global_.algo: sarsa  # the learner this env defaults to; algo= on the command line wins
  - _self_

id: pba_bench/AdviceGrid-v0
reward_threshold: 100.0     # the goal reached in every episode of the window
converge_window: 20
state_potential: pba_bench.examples.advice_grids:grid_closer   # for pbrs, and Q0 = Phi(s)
action_potential: pba_bench.examples.advice_grids:grid_toward_goal   # for ahead / back, and Q0 = phi(s, a)
advice_reward: pba_bench.examples.advice_grids:grid_good   # grid_bad: up or left (ours)
default_episodes: 400
