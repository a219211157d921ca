"""Shaping rules: the one place where F, the TD error and the actor target are made (which scheme
uses which form: ``pba_bench.schemes``).

Schemes (paper Sec. III-C and Algorithm AC-PBA):

* ``none``  F = 0
* ``pbrs``  F = gamma*phi(s') - phi(s)                          (PBRS, Ng et al.)
* ``ahead`` F = gamma*phi(s',a') - phi(s,a)                     (look-ahead PBA, eq. 1)
* ``back``  F = phi(s,a) - phi(s_-1,a_-1)/gamma                 (look-back PBA, eq. 2)

TD error: delta = r + F + gamma*V(s') - V(s). Actor target: delta + phi(s,a) for ``ahead`` (the
add-back that keeps the policy gradient unbiased, eq. 3 / Algorithm AC-PBA), delta otherwise
(Prop. 3: look-back needs no add-back).

Potentials themselves come from ``pba_bench.potentials`` (resolved from ``scheme.potential``).

Terminal convention: every potential of a terminal state is 0 and V(terminal) = 0. Without it the
shaping terms of an episodic task do not telescope to a constant and Prop. 1 fails. A trainer may
pass another state potential for terminal states (``phi_terminal``: the authors' gridworld code
has phi(goal) = 20); V(terminal) stays 0.
"""

from __future__ import annotations

import numba

from pba_bench import schemes

SCHEMES = schemes.TD_FORMS  # the forms of F, in the order of their codes
NONE, PBRS, AHEAD, BACK = range(len(SCHEMES))  # schemes.TD_FORMS's order


def scheme_id(name: str) -> int:
    """The ``shaped_td`` code of a scheme (its spec's ``td_form``: DPBA's F has look-ahead's form)."""
    return schemes.spec(name).td_code


@numba.njit(cache=True)
def shaped_td(scheme, r, gamma, terminated, phi_s, phi_next, phi_sa, phi_next_sa, phi_prev_sa, v_s, v_next,
              phi_terminal=0.0, lookback_addback=False):
    """One step of AC-PBA's advice rule: returns (r + F, delta, actor target).

    ``phi_s``/``phi_next`` are state potentials phi(s), phi(s'); ``phi_sa``/``phi_next_sa``/
    ``phi_prev_sa`` are action potentials phi(s,a), phi(s',a'), phi(s_-1,a_-1) (0 at an episode's
    first step). Only the terms the scheme uses are read. If ``terminated``, phi(s'), phi(s',a')
    and V(s') are taken as 0, whatever was passed; phi(s') as ``phi_terminal`` if that is not 0.

    ``scheme`` is one code; every other argument may be a scalar (the compiled tabular loops), or
    a numpy array or torch tensor over agents (the batched trainer); ``terminated`` is then a
    boolean array, or a 0/1 float tensor for torch (which will not subtract a bool tensor).

    ``lookback_addback`` (``back`` only): the actor target is delta + phi(s_-1,a_-1)/gamma, i.e.
    delta with look-back's own F replaced by phi(s,a), as the authors' mountain-car code has it
    (the paper's Algorithm adds nothing back for look-back).
    """
    alive = 1.0 - terminated  # multiply rather than branch, so arrays of agents work too
    phi_next = phi_next * alive
    phi_next_sa = phi_next_sa * alive
    v_next = v_next * alive
    if phi_terminal != 0.0:  # a branch, not a term: the default path stays bit for bit what it was
        phi_next = phi_next + phi_terminal * (1.0 - alive)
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
    if scheme == AHEAD:
        target = delta + phi_sa
    elif lookback_addback and scheme == BACK:
        target = delta + phi_prev_sa / gamma
    else:
        target = delta
    return shaped, delta, target


def shaped_reward(scheme, r, gamma, terminated, phi_s=0.0, phi_next=0.0, phi_sa=0.0, phi_prev_sa=0.0):
    """r + F alone, by ``shaped_td``'s own arithmetic (in plain Python): what a reward wrapper adds.

    For ``none``, ``pbrs`` and ``back``; look-ahead's F needs phi(s',a'), which no wrapper has.
    """
    return shaped_td.py_func(scheme, r, gamma, terminated, phi_s, phi_next, phi_sa, 0.0, phi_prev_sa, 0.0, 0.0)[0]
