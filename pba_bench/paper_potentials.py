"""The paper's potentials (Sec. V), as the plain functions ``scheme.potential`` points to by default.

A state potential (PBRS) is ``phi(obs, info) -> float``; an action potential (look-ahead and
look-back PBA) is ``phi(obs, action, info) -> float``. ``info`` is the env's info dict of that
step: the gridworld's holds the true cell in ``info["state"]`` (its observation is aliased).
Callers never evaluate a potential at a terminal state: terminal potentials are 0 by convention.

The mountain-car functions are marked ``@vectorized``: they also accept a leading batch axis
(``obs`` of shape (k, 2), ``action`` of shape (k, 1)) and then return k values, equal to k single
calls (tested). The batched trainer uses that fast path; any other function is called per agent.
"""

from __future__ import annotations

import numpy as np

from pba_bench.envs import puddle_jump as pj
from pba_bench.potentials import vectorized


def _row_potential(state: int, u0: float, u1: float) -> float:
    return u0 if state // pj.SIZE <= 1 else u1


def puddle_jump_pbrs(obs, info, *, u0: float = 0.0, u1: float = 0.1) -> float:
    """phi_PBRS(s) = u0 in rows 0-1 (before the puddle), u1 beyond it; s = ``info["state"]``."""
    return _row_potential(pj.state_index(*info["state"]), u0, u1)


def puddle_jump_pba(obs, action, info, *, u0: float = 0.0, u1: float = 0.1, advice_high: float = 0.15) -> float:
    """phi_PBA(s, a) = ``advice_high`` if a brings the agent closer to the goal in L1 distance.

    A blocked move is not closer; the jump from row 1, the only way across, is. The other actions
    share the value that makes the mean over the 5 actions equal phi_PBRS(s), as the paper
    stipulates (so the advice is a per-action refinement of the state potential).
    """
    s = pj.state_index(*info["state"])
    gx, gy = pj.GOAL
    x, y = pj.cell(s)
    closer = []
    for b in range(pj.N_ACTIONS):
        nx, ny = pj.cell(int(pj.TARGET[s, b]))
        closer.append(abs(gx - nx) + abs(gy - ny) < abs(gx - x) + abs(gy - y))
    if closer[int(action)]:
        return advice_high
    k = sum(closer)
    return (pj.N_ACTIONS * _row_potential(s, u0, u1) - k * advice_high) / (pj.N_ACTIONS - k)


@vectorized
def mountain_car_pbrs(obs, info):
    """phi_PBRS(s) = position + 2 (positive over the whole track, rising towards the goal)."""
    return np.asarray(obs, np.float64)[..., 0] + 2.0


@vectorized
def mountain_car_pba(obs, action, info):
    """phi_PBA(s, a) = 1 if a * velocity > 0 (push along the velocity: build momentum), else 0."""
    push = np.asarray(action, np.float64)[..., 0] * np.asarray(obs, np.float64)[..., 1]
    return np.where(push > 0, 1.0, 0.0)
