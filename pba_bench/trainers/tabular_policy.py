"""Softmax-table policy helpers shared by the tabular trainers (compiled; ``.py_func`` is plain Python).

They use ``math.exp``, not ``np.exp``: numba's ``math.exp`` and Python's are the same libm call,
bit for bit, while numpy's vectorised exp differs in the last bit for a few percent of inputs.
The helpers do not call each other, so that their ``.py_func`` versions make a reference loop
plain Python throughout.
"""

import math

import numba


@numba.njit(cache=True)
def softmax_row(theta, o, probs):
    """probs[:] = softmax(theta[o]) with the max subtracted; ``math.exp`` so both loops agree bitwise."""
    n = theta.shape[1]
    m = theta[o, 0]
    for b in range(1, n):
        if theta[o, b] > m:
            m = theta[o, b]
    z = 0.0
    for b in range(n):
        probs[b] = math.exp(theta[o, b] - m)
        z += probs[b]
    for b in range(n):
        probs[b] /= z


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
