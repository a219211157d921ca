# @package _global_
# Prop. 2: soft Q-learning with PBRS from Q0 learns exactly like unshaped soft Q-learning from Q0 + phi.
# Both agents train on the same seed (the same random stream); the summary holds the largest
# |Delta Q - Delta Q'| over all updates, the largest |Q' - Q - phi| and whether the actions agree.
# scheme.terminal_potential=1.0 breaks the terminal convention (V(terminal) := 0): the gap shows.
defaults:
  - override /algo: soft_q
  - override /scheme: pbrs

task: soft_q_equivalence
