"""Two recorded tabular runs compared update by update: the check behind Prop. 2's soft-Q
equivalence and Wiewiora's (``soft_q.equivalence``, ``td_equivalence``).

A recorded run's ``params`` hold one entry per update: ``trace_obs``, ``trace_action``, ``trace_dq``
(the change of Q at that entry) and, for a learner with a learned potential, ``trace_dphi`` (the
change of Phi at the same entry; 0 when absent).
"""

from __future__ import annotations

import numpy as np


def step_gaps(entry: np.ndarray, diff: np.ndarray) -> np.ndarray:
    """For updates k touching table entry ``entry[k]`` with difference ``diff[k]`` between the two
    agents' increments: the running sum of the differences at that entry after update k."""
    order = np.argsort(entry, kind="stable")
    sums = np.cumsum(diff[order])
    starts = np.r_[0, np.flatnonzero(np.diff(entry[order])) + 1]
    offsets = np.repeat(np.r_[0.0, sums[starts[1:] - 1]], np.diff(np.r_[starts, len(entry)]))
    gaps = np.empty(len(entry))
    gaps[order] = sums - offsets
    return gaps


def compare(shaped, plain, tolerance: float = 1e-9) -> dict:
    """Two recorded runs of which ``plain``'s Q should equal ``shaped``'s Q + Phi (its learned
    potential, if any) + (Q0' - Q0) at every step.

    Returns whether the action sequences agree, the updates compared (those while both agents took
    the same actions), the first disagreement of the actions (None: none), the largest gap
    |(Q + Phi)_k - Q'_k - (Q + Phi - Q')_0| at the entry updated at step k, and the first step whose
    gap exceeds ``tolerance`` (None: none).
    """
    a, b = shaped.params, plain.params
    n = min(len(a["trace_obs"]), len(b["trace_obs"]))
    same = (a["trace_obs"][:n] == b["trace_obs"][:n]) & (a["trace_action"][:n] == b["trace_action"][:n])
    agree = bool(same.all()) and len(a["trace_obs"]) == len(b["trace_obs"])
    common = n if same.all() else int(np.argmin(same))
    increment = a["trace_dq"][:common]
    if "trace_dphi" in a:
        increment = increment + a["trace_dphi"][:common]
    gaps = step_gaps(a["trace_obs"][:common] * a["Q"].shape[1] + a["trace_action"][:common],
                     increment - b["trace_dq"][:common])
    over = np.flatnonzero(np.abs(gaps) > tolerance)
    return {"actions_agree": agree, "steps_compared": common,
            "first_disagreement": None if agree else common,
            "max_abs_delta_q_gap": float(np.abs(gaps).max()) if common else 0.0,
            "first_gap_step": int(over[0]) if over.size else None}
