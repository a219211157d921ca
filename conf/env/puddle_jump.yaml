# The paper's 10x10 puddle-jump gridworld (Sec. V-A); see docs/configuration.md for why each default.
defaults:
  - puddle_jump_schema
  - override /algo@_global_.algo: ac_tabular  # the learner this env defaults to; algo= on the command line wins
  - _self_

name: puddle_jump
p_jump: 0.2              # jump success probability p_j (paper's Fig. "Average rewards", p_j = 0.2)
alias: true              # (8,9) observed as (9,8), as in the paper; false = diagnostic variant
max_episode_steps: 500   # time limit (truncation bootstraps from V(s')); the paper gives none
default_episodes: 300
converge_window: 10      # converged: trailing-10 mean env_return stays >= 0.95 * J* to the end
converge_fraction: 0.95
state_potential: pba_bench.paper_potentials:puddle_jump_pbrs   # the built-in potentials scheme.state_potential / action_potential default to
action_potential: pba_bench.paper_potentials:puddle_jump_pba
