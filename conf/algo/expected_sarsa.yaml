# Tabular Expected SARSA (van Seijen et al. 2009: the target's bootstrap is sum_b pi(b|s') Q(s',b) under the behaviour policy) with advice: schemes none | pbrs | ahead | back | dpba | pies.
defaults:
  - td_control_schema
  - _self_

name: expected_sarsa
lr: 0.1                    # alpha
gamma: 0.99
exploration: epsilon_greedy  # epsilon_greedy | boltzmann
epsilon: 0.1               # epsilon of the first episode ...
epsilon_final: 0.0         # ... falling linearly to this one (equal values: constant)
temperature: 1.0           # boltzmann only: pi(a|o) ~ exp(value / temperature)
q_init: zero               # zero | potential (Q0 = Phi(s), scheme.state_potential) | action_potential (Q0 = phi(s,a))
