# @package _global_
# setting=authors_code env=puddle_jump: the authors' notebook AC_Puddle_Jump.ipynb (github.com/baicenxiao/Shaping-Advice): every setting
# in which it differs from the paper's text, for env=puddle_jump algo=ac_tabular, all four schemes.
# Each line is one override of its own; docs/configuration.md#settings lists what each default is.
setting: authors_code
env:
  puddle: restart            # a move into the puddle sends the agent back to the start
  aliased_cell: [9, 8]       # the true (9,8) is observed as (8,9)
  goal_reward: 1000.0        # the goal step's reward (the paper's text: -0.05 + 1000)
  max_episode_steps: 1001    # the notebook stops after 1001 steps, bootstrapping the last
scheme:
  state_potential: pba_bench.paper_potentials:puddle_jump_authors_pbrs   # of the observation
  action_potential: pba_bench.paper_potentials:puddle_jump_authors_pba
  terminal_potential: 20.0   # the notebook's PBRS at the goal (V(goal) stays 0); PBRS only
  lookback_start: start_up   # phi(s_-1, a_-1) = phi(start, up) = 2 at a first step
algo:
  lr_actor: 0.001            # the paper's text says 0.2 (alpha_theta)
  lr_critic: 0.2             # the paper's text says 0.001 (alpha_omega)
  actor_update: taken_action # theta[o, a] += lr_actor * delta * (1 - pi(a|o)) only
