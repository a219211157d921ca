# gymnasium's MountainCarContinuous-v0 (paper Sec. V-B), reproduced bit for bit by a batched twin.
defaults:
  - mountain_car_schema
  - override /algo@_global_.algo: ac_nn  # the learner this env defaults to; algo= on the command line wins
  - _self_

name: mountain_car
action_cost: 0.1         # reward = 100 at the goal - action_cost * a^2; 0.1 is gymnasium's, 1.0 the paper's -|a|^2
max_episode_steps: 999   # gymnasium's time limit (truncation bootstraps from V(s'))
default_episodes: 250
converge_window: 10      # converged: the goal reached in >= 8 of the last 10 episodes (and from then on)
converge_min_successes: 8
state_potential: pba_bench.paper_potentials:mountain_car_pbrs   # the built-in potentials scheme.state_potential / action_potential default to
action_potential: pba_bench.paper_potentials:mountain_car_pba
