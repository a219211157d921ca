"""Shaping schemes and potentials: the one place where F, the TD error and the actor target are made.

Schemes (paper Sec. III-C and Algorithm AC-PBA):

* ``none``  F = 0
* ``pbrs``  F = gamma*phi(s') - phi(s)                          (PBRS, Ng et al.)
* ``ahead`` F = gamma*phi(s',a') - phi(s,a)                     (look-ahead PBA, eq. 1)
* ``back``  F = phi(s,a) - phi(s_-1,a_-1)/gamma                 (look-back PBA, eq. 2)

TD error: delta = r + F + gamma*V(s') - V(s). Actor target: delta + phi(s,a) for ``ahead`` (the
add-back that keeps the policy gradient unbiased, eq. 3 / Algorithm AC-PBA), delta otherwise
(Prop. 3: look-back needs no add-back).

Terminal convention: every potential of a terminal state is 0 and V(terminal) = 0. Without it the
shaping terms of an episodic task do not telescope to a constant and Prop. 1 fails.
"""

from __future__ import annotations

import numba
import numpy as np

from pba_bench.envs import puddle_jump as pj

SCHEMES = ("none", "pbrs", "ahead", "back")
NONE, PBRS, AHEAD, BACK = range(len(SCHEMES))


def scheme_id(name: str) -> int:
    """Integer code of a scheme name (what the compiled loops take)."""
    return SCHEMES.index(name)


@numba.njit(cache=True)
def shaped_td(scheme, r, gamma, terminated, phi_s, phi_next, phi_sa, phi_next_sa, phi_prev_sa, v_s, v_next):
    """One step of AC-PBA's advice rule: returns (r + F, delta, actor target).

    ``phi_s``/``phi_next`` are state potentials phi(s), phi(s'); ``phi_sa``/``phi_next_sa``/
    ``phi_prev_sa`` are action potentials phi(s,a), phi(s',a'), phi(s_-1,a_-1) (0 at an episode's
    first step). Only the terms the scheme uses are read. If ``terminated``, phi(s'), phi(s',a')
    and V(s') are taken as 0, whatever was passed.

    ``scheme`` is one code; every other argument may be a scalar (the compiled tabular loops), or
    a numpy array or torch tensor over agents (the batched trainer); ``terminated`` is then a
    boolean array, or a 0/1 float tensor for torch (which will not subtract a bool tensor).
    """
    alive = 1.0 - terminated  # multiply rather than branch, so arrays of agents work too
    phi_next = phi_next * alive
    phi_next_sa = phi_next_sa * alive
    v_next = v_next * alive
    if scheme == PBRS:
        f = gamma * phi_next - phi_s
    elif scheme == AHEAD:
        f = gamma * phi_next_sa - phi_sa
    elif scheme == BACK:
        f = phi_sa - phi_prev_sa / gamma
    else:
        f = 0.0
    shaped = r + f
    delta = shaped + gamma * v_next - v_s
    target = delta + phi_sa if scheme == AHEAD else delta
    return shaped, delta, target


def mountain_car_potentials(position, velocity, action, terminated):
    """The paper's mountain-car potentials (Sec. V-B), 0 at terminal states, elementwise over agents.

    phi_PBRS(s) = p + 2 (so that it is positive); phi_PBA(s, a) = 1 if a*v > 0 (push along the
    velocity: build momentum) else 0. ``action`` is the unclipped sample. Returns (phi_s, phi_sa).
    """
    alive = ~np.asarray(terminated, dtype=bool)
    phi_s = np.where(alive, np.asarray(position, np.float64) + 2.0, 0.0)
    phi_sa = np.where(alive & (np.asarray(action, np.float64) * velocity > 0), 1.0, 0.0)
    return phi_s, phi_sa


def puddle_jump_potentials(u0: float, u1: float, advice_high: float) -> tuple[np.ndarray, np.ndarray]:
    """The paper's gridworld potentials over true states: (phi_PBRS[s], phi_PBA[s, a]).

    phi_PBRS(s) = u0 in rows 0-1, u1 elsewhere. phi_PBA(s, a) = ``advice_high`` when a brings the
    agent closer to the goal in L1 distance (a blocked move is not closer; the jump from row 1,
    the only way across, counts as closer), otherwise the value that makes the mean over the 5
    actions equal phi_PBRS(s). Both are 0 at the goal (terminal).
    """
    phi_s = np.where(np.arange(pj.N_STATES) // pj.SIZE <= 1, u0, u1).astype(np.float64)
    phi_sa = np.empty((pj.N_STATES, pj.N_ACTIONS))
    gx, gy = pj.GOAL
    for s in range(pj.N_STATES):
        x, y = pj.cell(s)
        closer = np.zeros(pj.N_ACTIONS, dtype=bool)
        for a in range(pj.N_ACTIONS):
            nx, ny = pj.cell(int(pj.TARGET[s, a]))
            closer[a] = abs(gx - nx) + abs(gy - ny) < abs(gx - x) + abs(gy - y)
        k = int(closer.sum())
        rest = (pj.N_ACTIONS * phi_s[s] - k * advice_high) / (pj.N_ACTIONS - k)
        phi_sa[s] = np.where(closer, advice_high, rest)
    phi_s[pj.GOAL_STATE] = 0.0
    phi_sa[pj.GOAL_STATE] = 0.0
    phi_s.flags.writeable = False
    phi_sa.flags.writeable = False
    return phi_s, phi_sa
