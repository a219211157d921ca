# Tabular advantage actor-critic, Algorithm AC-PBA, with the paper's gridworld settings.
defaults:
  - ac_tabular_schema
  - _self_

name: ac_tabular
lr_actor: 0.2     # alpha_theta (paper)
lr_critic: 0.001  # alpha_omega (paper)
gamma: 1.0        # paper
