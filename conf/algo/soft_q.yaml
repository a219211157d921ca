# Tabular soft Q-learning (paper Sec. IV) on the gridworld's observations; schemes none | pbrs.
defaults:
  - soft_q_schema
  - _self_

name: soft_q
alpha: 1.0       # temperature, as in the paper's Sec. IV (alpha = 1)
gamma: 0.99      # bounded soft values (gamma = 1 diverges: alpha*ln 5 > 0.05 per step)
lr: 0.1          # lambda, eq. 11
q_init: zero     # zero | potential (Q0 + phi(s): the agent of Prop. 2)
