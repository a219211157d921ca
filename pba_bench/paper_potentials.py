"""The paper's potentials (Sec. V), as the plain functions ``scheme.potential`` points to by default.

A state potential (PBRS) is ``phi(obs, info) -> float``; an action potential (look-ahead and
look-back PBA) is ``phi(obs, action, info) -> float``. ``info`` is the env's info dict of that
step: the gridworld's holds the true cell in ``info["state"]`` (its observation is aliased).
Callers never evaluate a potential at a terminal state: terminal potentials are 0 by convention
(``scheme.terminal_potential`` sets another value for PBRS).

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


# The authors' gridworld potentials, read from AC_Puddle_Jump.ipynb (baicenxiao/Shaping-Advice;
# its PBRS and PBA functions, with u0 = 10, u1 = 100 as the notebook calls them). They are
# functions of the observation (the notebook passes its observed cell index), in this repo's
# coordinates: y = obs // 10, x = obs % 10. Their value at the goal is not 0 (PBRS: 20); the
# notebook's critic never updates V(goal), which stays 0. Under setting=authors_code that value
# enters PBRS as scheme.terminal_potential=20.


def puddle_jump_authors_pbrs(obs, info, *, u0: float = 10.0, u1: float = 100.0) -> float:
    """phi(o) = u0/5 in rows 0-1, 0 in the puddle row 2, u1/5 in rows 3-9, the goal included."""
    y = int(obs) // pj.SIZE
    if y < pj.PUDDLE_ROW:
        return u0 / 5
    return 0.0 if y == pj.PUDDLE_ROW else u1 / 5


def puddle_jump_authors_pba(obs, action, info, *, u0: float = 10.0, u1: float = 100.0) -> float:
    """phi(o, a) of the notebook: row 0: u0*0.2 for every action; row 1: jump u0*0.6, others u0*0.1;
    row 2: 0; rows 3-8: up or right u1*0.7/2 off the last column, up u1*0.6 on it (x = 9);
    row 9: right u1*0.6; every other action of rows 3-9 u1*0.1 (the notebook's arithmetic)."""
    x, y = int(obs) % pj.SIZE, int(obs) // pj.SIZE
    action = int(action)
    if y == 0:
        return u0 * 0.2
    if y == 1:
        return u0 * 0.6 if action == pj.JUMP else u0 * 0.1
    if y == pj.PUDDLE_ROW:
        return 0.0
    if y == pj.SIZE - 1:
        return u1 * 0.6 if action == pj.RIGHT else u1 * 0.1
    if x == pj.SIZE - 1:
        return u1 * 0.6 if action == pj.UP else u1 * 0.1
    return u1 * 0.7 / 2 if action in (pj.UP, pj.RIGHT) else u1 * 0.1


@vectorized
def mountain_car_pbrs(obs, info):
    """phi_PBRS(s) = position + 2 (positive over the whole track, rising towards the goal)."""
    return np.asarray(obs, np.float64)[..., 0] + 2.0


@vectorized
def mountain_car_authors_pba(obs, action, info):
    """The authors' notebook's phi(s, a) = 1 if velocity * (a - 1) > 0, else 0: with the clipped
    a <= 1, 1 iff the car moves left and a < 1 (setting=authors_code env=mountain_car)."""
    push = (np.asarray(action, np.float64)[..., 0] - 1.0) * np.asarray(obs, np.float64)[..., 1]
    return np.where(push > 0, 1.0, 0.0)


@vectorized
def mountain_car_pba(obs, action, info):
    """phi_PBA(s, a) = 1 if a * velocity > 0 (push along the velocity: build momentum), else 0."""
    push = np.asarray(action, np.float64)[..., 0] * np.asarray(obs, np.float64)[..., 1]
    return np.where(push > 0, 1.0, 0.0)
