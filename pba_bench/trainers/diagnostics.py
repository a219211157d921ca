"""Per-update diagnostics: what a learner's updates computed, as one row per episode (``diagnostics.csv``).

On by default (``diagnostics=true``); ``diagnostics=false`` skips them (measured by
``scripts/bench.py``: 3-15 % of a compiled tabular step, 14 % of a fused neural one at N = 10). The loops only
read what they already computed (the TD error, the value, the policy, F, the
gradients), so a run's training bytes are the same with or without them (the trajectory tests
compare curves and parameters as before). Per step a loop adds to an (episodes, k) array of sums
in a fixed order (``add``); the means are the sums divided by the episode's length, in numpy.
The compiled loops and their plain references call the same ``add`` (``.py_func`` in the plain
ones), so their diagnostics agree bit for bit where their training does.

Columns (a learner writes those it has, in this order):

- ``td_error_abs``: mean |delta_t| over the episode's updates (delta as the learner updates with it);
- ``value``: mean value of the updated state: V(o_t) (actor-critics, before the update), the soft
  value alpha log sum exp Q(o_t, .)/alpha (soft-Q), max_a Q(o_t, a) (Q-learning, SARSA);
- ``entropy``: mean entropy (nats) of the policy at o_t: the actor's (at the update), soft-Q's
  Boltzmann policy, the behaviour policy Q-learning and SARSA drew a_t from;
- ``shaping_abs``: mean |F_t| (the shaped minus the env reward);
- ``actor_grad_norm``, ``critic_grad_norm`` (neural): mean L2 norm of the loss gradient of each
  network's parameters at the update;
- ``exploration``: the episode's epsilon where it is scheduled (epsilon-greedy Q-learning, SARSA).
"""

from __future__ import annotations

import numba
import numpy as np

COLUMNS = ("td_error_abs", "value", "entropy", "shaping_abs", "actor_grad_norm", "critic_grad_norm", "exploration")
TABULAR = COLUMNS[:4]  # what every tabular loop adds per step
NEURAL = COLUMNS[:6]


@numba.njit(cache=True)
def add(sums, ep, delta, value, entropy_, shaping):
    """sums[ep] += (|delta|, value, entropy, |F|): one update of a tabular loop."""
    sums[ep, 0] += abs(delta)
    sums[ep, 1] += value
    sums[ep, 2] += entropy_
    sums[ep, 3] += abs(shaping)


@numba.njit(cache=True)
def softmax_entropy(table, o, temperature, probs, soft_value):
    """The entropy of softmax(table[o] / temperature) from what ``boltzmann_row`` computed (``probs``
    and its return, the soft value m + temperature log z): log z - sum_b p_b (table[o, b] - m) /
    temperature, with no logarithm per action (the loops call this at every step)."""
    m = table[o, 0]
    for b in range(1, table.shape[1]):
        if table[o, b] > m:
            m = table[o, b]
    h = (soft_value - m) / temperature
    for b in range(table.shape[1]):
        h -= probs[b] * (table[o, b] - m) / temperature
    return h


@numba.njit(cache=True)
def row_max(table, o):
    """max_a table[o, a]."""
    m = table[o, 0]
    for b in range(1, table.shape[1]):
        if table[o, b] > m:
            m = table[o, b]
    return m


def zeros(episodes: int, on: bool = True, columns: tuple[str, ...] = TABULAR) -> np.ndarray:
    """The per-episode sums a loop fills (float64, one column per diagnostic); no rows when not
    ``on`` (``diagnostics=false``): the loops then compute nothing of them."""
    return np.zeros((episodes if on else 0, len(columns)))


def means(sums: np.ndarray, length: np.ndarray, columns: tuple[str, ...] = TABULAR) -> dict[str, np.ndarray] | None:
    """Per-episode means (sums / the episode's updates) as named columns; None without rows."""
    if sums.shape[0] == 0:
        return None
    steps = np.maximum(np.asarray(length, np.float64), 1.0)[:, None]
    return {name: sums[:, j] / steps[:, 0] for j, name in enumerate(columns)}
