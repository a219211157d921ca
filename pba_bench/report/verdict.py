"""Verdicts by one stated rule, and the multiple-comparison adjustment every table of tests uses.

``verdict(value, low, high, margin)``: a reported value against our 95 % interval [low, high] of the
same quantity: ``disagree`` if the value lies outside it; inside it, ``agree`` when the interval is at
most ``margin`` wide, else ``inconclusive`` (our runs cannot tell the value from others that far
apart). ``combined``: one verdict from several measures of one claim (any disagree wins, then any
inconclusive). ``bh``: Benjamini-Hochberg adjusted p-values (``scipy.stats.false_discovery_control``),
NaN left out and kept.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sps

AGREE, DISAGREE, INCONCLUSIVE = "agree", "disagree", "inconclusive"
# The margins the claims use, stated once: an interval wider than this cannot confirm agreement.
SHARE_MARGIN_POINTS = 30.0  # a share of runs, in percentage points
RETURN_MARGIN_SHARE = 0.10  # a mean return: 10 % of the reported value's magnitude
SIGNIFICANT = 0.05  # an adjusted p below this is a finding (bold in the tables)


def verdict(value: float, low: float, high: float, margin: float) -> str:
    """The rule of the module docstring; NaN bounds (no interval) give ``inconclusive``."""
    if np.isnan(low) or np.isnan(high):
        return INCONCLUSIVE
    if value < low or value > high:
        return DISAGREE
    return AGREE if high - low <= margin else INCONCLUSIVE


def combined(verdicts) -> str:
    """One claim's verdict from its measures' verdicts: disagree if any, else inconclusive if any."""
    verdicts = list(verdicts)
    return DISAGREE if DISAGREE in verdicts else INCONCLUSIVE if INCONCLUSIVE in verdicts or not verdicts else AGREE


def bh(p_values) -> np.ndarray:
    """Benjamini-Hochberg adjusted p-values over every finite entry at once; NaN stays NaN."""
    p = np.asarray(p_values, float)
    out = np.full(p.shape, np.nan)
    ok = np.isfinite(p)
    if ok.any():
        out[ok] = sps.false_discovery_control(p[ok])
    return out


def bold_if_significant(text: str, p_adjusted: float) -> str:
    """``text`` in bold where the adjusted p is below ``SIGNIFICANT``."""
    return f"**{text}**" if np.isfinite(p_adjusted) and p_adjusted < SIGNIFICANT else text
