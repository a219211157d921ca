"""Softmax-table policy helpers shared by the tabular trainers (compiled; ``.py_func`` is plain Python).

They use ``math.exp``, not ``np.exp``: numba's ``math.exp`` and Python's are the same libm call,
bit for bit, while numpy's vectorised exp differs in the last bit for a few percent of inputs.
The helpers do not call each other, so that their ``.py_func`` versions make a reference loop
plain Python throughout.
"""

import math

import numba


@numba.njit(cache=True)
def boltzmann_row(table, o, temperature, probs):
    """probs[:] = softmax(table[o] / temperature) (max subtracted); returns the soft value
    temperature * log sum_a exp(table[o, a] / temperature). With temperature 1 this is the
    actor's softmax policy (x / 1.0 == x, so no bit changes)."""
    n = table.shape[1]
    m = table[o, 0]
    for b in range(1, n):
        if table[o, b] > m:
            m = table[o, b]
    z = 0.0
    for b in range(n):
        probs[b] = math.exp((table[o, b] - m) / temperature)
        z += probs[b]
    for b in range(n):
        probs[b] /= z
    return m + temperature * math.log(z)


@numba.njit(cache=True)
def sample_action(probs, u):
    """Inverse-CDF draw from the distribution ``probs`` with the uniform ``u``."""
    c = 0.0
    n = probs.shape[0]
    for b in range(n - 1):
        c += probs[b]
        if u < c:
            return b
    return n - 1
