"""Potentials for gymnasium's discrete ``MountainCar-v0`` (obs: position x, velocity v; actions 0
push left, 1 no push, 2 push right; -1 per step; solved at a mean return of -110).

The track's dynamics are v' = v + (a - 1) 0.001 - 0.0025 cos(3x): gravity is the force of the
potential energy U(x) = (0.0025 / 3) sin(3x) per unit mass, so a car's mechanical energy is
E = v^2 / 2 + U(x). Reaching the goal at x = 0.5 from rest at the valley's bottom (x = -pi/6) needs
about U(0.5) - U(-pi/6) = 0.00166 of it: the car must pump energy, which is the whole difficulty.
"""

import math

GRAVITY = 0.0025
ENERGY_TO_GOAL = GRAVITY / 3 * (math.sin(1.5) + 1.0)  # U(0.5) - U(-pi/6)


def energy(obs, info) -> float:
    """PBRS: the car's mechanical energy v^2/2 + (0.0025/3) sin(3x), in units of the energy that
    the goal needs above the valley's bottom (about -0.5 at rest there, 0.5 at the goal at rest)."""
    x, v = float(obs[0]), float(obs[1])
    return (0.5 * v * v + GRAVITY / 3 * math.sin(3.0 * x)) / ENERGY_TO_GOAL


def push_along_velocity(obs, action, info) -> float:
    """PBA: 1 for pushing the way the car moves (which adds energy: its power is force x velocity),
    0 otherwise; at rest, pushing either way counts."""
    v = float(obs[1])
    push = int(action) - 1  # -1, 0, +1
    return 1.0 if push != 0 and (v == 0.0 or (push > 0) == (v > 0.0)) else 0.0
