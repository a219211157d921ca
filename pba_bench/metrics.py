"""Per-run summary statistics and the convergence test, from a run's curve alone; the one quantile rule
for censored quantities (episodes or steps to converge over all seeds)."""

from __future__ import annotations

import numpy as np


def _holds_from(ok: np.ndarray, window: int) -> int | None:
    """ok[i]: the condition on the window of episodes i+1..i+window. The first episode count n from
    which it holds to the end, or None."""
    if ok.size == 0 or not ok[-1]:
        return None
    bad = np.flatnonzero(~ok)
    return int((0 if bad.size == 0 else bad[-1] + 1) + window)


def episodes_to_converge_by_return(env_return: np.ndarray, window: int, threshold: float) -> int | None:
    """Smallest n >= window such that every trailing-``window`` mean from episode n on is >= threshold.

    n counts episodes (1-based: the mean over episodes n-window+1..n). None if it never holds.
    """
    if len(env_return) < window:
        return None
    trailing = np.convolve(env_return, np.ones(window) / window, mode="valid")
    return _holds_from(trailing >= threshold, window)


def episodes_to_converge_by_successes(reached: np.ndarray, window: int, min_successes: int) -> int | None:
    """Smallest n >= window such that every trailing window from episode n on holds at least
    ``min_successes`` goal-reaching episodes (counted exactly, in integers). None if never."""
    if len(reached) < window:
        return None
    counts = np.convolve(np.asarray(reached, np.int64), np.ones(window, np.int64), mode="valid")
    return _holds_from(counts >= min_successes, window)


def early_return(env_return: np.ndarray, n: int) -> float:
    """The early-learning measure every report uses: the mean env return over the first ``n``
    episodes (all of them when there are fewer)."""
    return float(np.asarray(env_return, dtype=float)[:n].mean())


def censored(values) -> np.ndarray:
    """Episodes (or steps) to converge as floats over all runs: a run that never converged (None or
    NaN) is +inf, "more than its budget"."""
    return np.array([np.inf if v is None or (isinstance(v, float) and np.isnan(v)) else float(v)
                     for v in np.asarray(values, dtype=object).ravel()], dtype=float)


QUANTILE_RULE = "Hyndman-Fan type 2 (the inverse empirical CDF, averaged at its steps) over all runs, never = +inf"


def quantiles(values, qs) -> np.ndarray:
    """``QUANTILE_RULE``: per q in ``qs``, with x_(1) <= ... <= x_(n) the sorted values (+inf for a
    censored run) and j = n q: x_(ceil j) if j is not whole, else the mean of x_(j) and x_(j+1)
    (x_(1) at q = 0, x_(n) at q = 1). A quantile touching a censored run is +inf, so no censored run
    ever lies inside a finite quantile or interval. NaN for no values."""
    x = np.sort(censored(values))
    n = x.size
    out = []
    for q in np.atleast_1d(np.asarray(qs, float)):
        if n == 0:
            out.append(np.nan)
            continue
        j = n * q
        whole = abs(j - round(j)) < 1e-9
        if whole:
            j = int(round(j))
            lo, hi = x[max(j, 1) - 1], x[min(j + 1, n) - 1]
            out.append(float((lo + hi) / 2))  # inf when either is censored
        else:
            out.append(float(x[int(np.ceil(j)) - 1]))
    return np.array(out)


def median(values) -> float:
    """The median by ``QUANTILE_RULE``."""
    return float(quantiles(values, [0.5])[0])


def summarize(curve: dict[str, np.ndarray], convergence: dict, env_steps: int | None = None,
              episode_end_steps: np.ndarray | None = None) -> dict:
    """The deterministic part of ``summary.json``: sizes, early mean return, late success, and the env's
    ``convergence`` fields (``converged``: True, False or None when the env has no rule;
    ``episodes_to_converge``; the rule's own fields after them). ``env_steps``: the steps trained
    (default: the curve's; a step budget also counts the unfinished episodes' steps). With
    ``episode_end_steps`` (env steps done when each episode ended, several envs stepped together)
    also ``env_steps_to_converge``: those at the converging episode's end (None if it never did)."""
    env_return = curve["env_return"]
    reached = curve["reached_goal"]
    extra = {k: v for k, v in convergence.items() if k not in ("converged", "episodes_to_converge")}
    return {
        "episodes": int(len(env_return)),
        "env_steps": int(curve["length"].sum()) if env_steps is None else int(env_steps),
        "mean_return_first_100": early_return(env_return, 100),
        "success_rate_last_50": float(reached[-50:].mean()),
        "mean_return_last_10": float(env_return[-10:].mean()),
        "converged": convergence["converged"],
        "episodes_to_converge": convergence["episodes_to_converge"],
        **extra,
        **({} if episode_end_steps is None else {"env_steps_to_converge": _steps_at(
            episode_end_steps, convergence["episodes_to_converge"])}),
    }


def _steps_at(episode_end_steps: np.ndarray, episode: int | None) -> int | None:
    """The env steps done when 1-based ``episode`` ended (None for None)."""
    return None if episode is None else int(episode_end_steps[int(episode) - 1])


def summarize_evaluation(points: dict[str, np.ndarray]) -> dict:
    """The evaluation part of ``summary.json`` (runs with ``eval_every`` > 0): the number of points and
    the last point's mean env return and terminated share (the final evaluation)."""
    return {"eval_points": int(len(points["episode"])),
            "final_eval_return": float(points["return_mean"][-1]) if len(points["episode"]) else None,
            "final_eval_terminated_share": float(points["terminated_share"][-1]) if len(points["episode"]) else None}
