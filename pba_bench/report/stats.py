"""Statistics for the report, all from scipy.stats (no hand-rolled intervals or tests)."""

from __future__ import annotations

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
N_RESAMPLES = 9999
# A learning curve's band (one CI per episode, drawn as shading) takes 999: 10x less work for a
# 2,000-run sweep's report; the tables' intervals keep 9999.
BAND_RESAMPLES = 999
SEED = 0  # fixed, so a report is reproducible


def wilson_interval(successes: int, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion."""
    ci = stats.binomtest(int(successes), int(n)).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return float(ci.low), float(ci.high)


def _mean(x, axis=-1):
    return np.mean(x, axis=axis)


def bootstrap_mean_ci(values: np.ndarray, n_resamples: int = N_RESAMPLES) -> tuple[float, float]:
    """95 % percentile-bootstrap CI of the mean along the first axis (NaN for fewer than 2 values).

    ``values`` may be 2-D (seeds x episodes): one vectorised bootstrap gives a CI per column.
    """
    values = np.asarray(values, float)
    if values.shape[0] < 2:
        nan = np.full(values.shape[1:], np.nan) if values.ndim > 1 else np.nan
        return nan, nan
    res = stats.bootstrap((values,), _mean, axis=0, vectorized=True, confidence_level=CONFIDENCE,
                          n_resamples=n_resamples, method="percentile", rng=np.random.default_rng(SEED))
    if values.ndim > 1:
        return res.confidence_interval.low, res.confidence_interval.high
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def _median(x, axis=-1):
    # metrics.QUANTILE_RULE (Hyndman-Fan type 2, numpy's "averaged_inverted_cdf"), on finite stand-ins
    return np.percentile(x, 50, axis=axis, method="averaged_inverted_cdf")


def bootstrap_median_ci(values: np.ndarray, n_resamples: int = N_RESAMPLES) -> tuple[float, float]:
    """95 % percentile-bootstrap CI of the median by ``metrics.QUANTILE_RULE``; NaN for fewer than 2
    values. Inf ("not reached") is carried through the bootstrap as one value above every finite one;
    a bound above every finite value reads back as inf, so no interval that a censored run touches is
    finite."""
    values = np.asarray(values, float)
    if values.size < 2:
        return np.nan, np.nan
    finite = values[np.isfinite(values)]
    top = finite.max() if finite.size else 0.0
    above = top + 1.0  # stands for inf: above every finite value
    res = stats.bootstrap((np.where(np.isfinite(values), values, above),), _median, vectorized=True,
                          confidence_level=CONFIDENCE, n_resamples=n_resamples, method="percentile",
                          rng=np.random.default_rng(SEED))
    low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
    return (np.inf if low > top else low), (np.inf if high > top else high)


def _diff(x, y, axis=-1):
    return np.mean(x, axis=axis) - np.mean(y, axis=axis)


def compare_means(x: np.ndarray, y: np.ndarray) -> dict:
    """Difference of means x - y, its 95 % bootstrap CI and a two-sided permutation-test p-value."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    out = {"diff": float(x.mean() - y.mean()), "ci_low": np.nan, "ci_high": np.nan, "p_value": np.nan}
    if len(x) < 2 or len(y) < 2:
        return out
    if np.ptp(np.r_[x, y]) == 0:
        out.update(ci_low=0.0, ci_high=0.0, p_value=1.0)
        return out
    boot = stats.bootstrap((x, y), _diff, vectorized=True, confidence_level=CONFIDENCE, n_resamples=N_RESAMPLES,
                           method="percentile", rng=np.random.default_rng(SEED))
    perm = stats.permutation_test((x, y), _diff, permutation_type="independent", vectorized=True,
                                  n_resamples=N_RESAMPLES, alternative="two-sided", rng=np.random.default_rng(SEED))
    out.update(ci_low=float(boot.confidence_interval.low), ci_high=float(boot.confidence_interval.high),
               p_value=float(perm.pvalue))
    return out
