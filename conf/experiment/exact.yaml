# @package _global_
# Exact analysis of the gridworld at the configured env.p_jump / env.alias (no sampling): J* of the
# fully observed MDP, the best memoryless policy on observations (certified when it attains J*),
# its action probabilities at the aliased observation and its expected episode length.
task: exact
