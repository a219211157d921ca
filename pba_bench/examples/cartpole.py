"""Example potentials for gymnasium's ``CartPole-v1`` (obs: cart position, cart velocity, pole angle,
pole angular velocity; actions: 0 push left, 1 push right).

    pba-bench -m env=gym env.id=CartPole-v1 algo=ac_nn scheme=none,pbrs,ahead,back \\
        scheme.state_potential=pba_bench.examples.cartpole:upright \\
        scheme.action_potential=pba_bench.examples.cartpole:push_under_the_lean
"""

ANGLE_LIMIT = 0.2095  # rad: the episode ends beyond it (12 degrees)


def upright(obs, info) -> float:
    """PBRS: 1 with the pole upright, 0 at the angle where the episode ends."""
    return 1.0 - abs(float(obs[2])) / ANGLE_LIMIT


def push_under_the_lean(obs, action, info) -> float:
    """PBA: 1 for pushing the cart toward the side the pole leans to (which rights it), else 0."""
    leans_right = float(obs[2]) + 0.5 * float(obs[3]) > 0.0
    return 1.0 if (action == 1) == leans_right else 0.0
