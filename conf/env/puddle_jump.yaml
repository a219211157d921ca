# The paper's 10x10 puddle-jump gridworld (Sec. V-A); see README "Config groups" for why each default.
defaults:
  - puddle_jump_schema
  - _self_

name: puddle_jump
p_jump: 0.2              # jump success probability p_j (paper's Fig. "Average rewards", p_j = 0.2)
alias: true              # (8,9) observed as (9,8), as in the paper; false = diagnostic variant
max_episode_steps: 500   # time limit (truncation bootstraps from V(s')); the paper gives none
u0: 0.0                  # phi_PBRS in rows 0-1
u1: 0.1                  # phi_PBRS in rows >= 3 (u1 > u0 rewards crossing the puddle)
advice_high: 0.15        # phi_PBA of an action that brings the agent closer to the goal (L1)
default_episodes: 300
converge_window: 10      # converged: trailing-10 mean env_return stays >= 0.95 * J* to the end
converge_fraction: 0.95
