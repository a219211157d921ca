"""An example potential for gymnasium's ``Acrobot-v1`` (obs: cos, sin of both joint angles, their velocities)."""


def tip_height(obs, info) -> float:
    """PBRS: the tip's height, -cos(theta1) - cos(theta1 + theta2), in [-2, 2] (the goal: above 1)."""
    cos1, sin1, cos2, sin2 = (float(v) for v in obs[:4])
    return -cos1 - (cos1 * cos2 - sin1 * sin2)
