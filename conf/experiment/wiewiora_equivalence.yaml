# @package _global_
# Wiewiora's equivalences for Q-learning and SARSA (docs/theory.md): (a) PBRS from Q0 learns exactly
# like no shaping from Q0 + Phi(s); (b) look-ahead advice acting on Q + phi learns exactly like no
# advice from Q0 + phi(s,a). Both agents of a pair train on the same seed (the same random stream);
# the summary holds, per pair, the largest |Delta Q - Delta Q'|, the largest |Q' - Q - phi| at the
# end and whether the actions agree. The potentials are scheme.state_potential / action_potential.
defaults:
  - override /algo: q_learning
  - override /scheme: none

task: wiewiora_equivalence
