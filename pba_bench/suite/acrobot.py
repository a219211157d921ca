"""Potentials for gymnasium's ``Acrobot-v1`` (obs: cos/sin of both joint angles, then the angular
velocities theta1', theta2'; actions 0, 1, 2 apply torque -1, 0, +1 at the second joint; -1 per
step; solved at a mean return of -100)."""

from pba_bench.examples.acrobot import tip_height  # PBRS: the tip's height in [-2, 2]; the goal is above 1

__all__ = ["tip_height", "torque_along_swing"]


def torque_along_swing(obs, action, info) -> float:
    """PBA: 1 for a torque in the direction the second link already swings (theta2' > 0: torque +1),
    which adds energy to the swing as a child pumps a playground swing; 0 for no torque or against it.
    The torque acts on the second joint only, so its own velocity is the one that says which way helps."""
    torque = int(action) - 1
    swing = float(obs[5])
    return 1.0 if torque != 0 and (torque > 0) == (swing > 0.0) else 0.0
