"""Per-group tables: the convergence table (Table 1 on mountain car) and scheme-vs-none comparisons."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pba_bench.report import stats


def _label(keys: list[str], values) -> str:
    values = values if isinstance(values, tuple) else (values,)
    return ", ".join(f"{k}={v}" for k, v in zip(keys, values)) or "all runs"


def convergence_table(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """Per group: runs, % converged with a Wilson 95 % CI, episodes to converge (median, IQR; a run
    that never converged counts as more than its episodes), mean return over the first 100 episodes
    with a bootstrap 95 % CI. Runs of an env without a convergence rule (``converged: null``) have
    no verdict: a group of only those has no percentage (NaN)."""
    rows = []
    for values, g in (runs.groupby(keys, sort=True, dropna=False) if keys else [((), runs)]):
        n = len(g)
        verdicts = g["converged"].dropna()
        k = int(verdicts.astype(bool).sum())
        low, high = stats.wilson_interval(k, len(verdicts)) if len(verdicts) else (np.nan, np.nan)
        # Never converged = +inf; quartiles by the "lower" method are observed values, so one that
        # lands on a never-converged run reads "> episodes" instead of interpolating with inf.
        etc = g["episodes_to_converge"].astype(float).fillna(np.inf).to_numpy()
        q25, med, q75 = np.percentile(etc, [25, 50, 75], method="lower")
        first100 = g["mean_return_first_100"].to_numpy(float)
        m_low, m_high = stats.bootstrap_mean_ci(first100)
        rows.append({**dict(zip(keys, values if isinstance(values, tuple) else (values,))),
                     "runs": n, "converged": k,
                     "converged_pct": 100 * k / len(verdicts) if len(verdicts) else np.nan,
                     "converged_ci_low_pct": 100 * low, "converged_ci_high_pct": 100 * high,
                     "episodes_to_converge_median": med, "episodes_to_converge_q25": q25,
                     "episodes_to_converge_q75": q75, "episodes": int(g["episodes"].max()),
                     "mean_return_first_100": float(first100.mean()),
                     "mean_return_first_100_ci_low": m_low, "mean_return_first_100_ci_high": m_high})
    return pd.DataFrame(rows)


def _episodes(value: float, episodes: int) -> str:
    return f"> {episodes}" if not np.isfinite(value) else f"{value:g}"


def convergence_markdown(table: pd.DataFrame, keys: list[str], title: str) -> str:
    """The convergence table as Markdown."""
    head = [*keys, "runs", "converged (95 % Wilson CI)", "episodes to converge: median [IQR]",
            "mean return, first 100 episodes (95 % bootstrap CI)"]
    lines = [f"## {title}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table.iterrows():
        conv = (f"{r.converged_pct:.0f} % ({r.converged_ci_low_pct:.0f}–{r.converged_ci_high_pct:.0f} %)"
                if np.isfinite(r.converged_pct) else "n/a (the env has no threshold)")
        etc = (f"{_episodes(r.episodes_to_converge_median, r.episodes)} "
               f"[{_episodes(r.episodes_to_converge_q25, r.episodes)}, {_episodes(r.episodes_to_converge_q75, r.episodes)}]")
        ret = f"{r.mean_return_first_100:.2f} ({r.mean_return_first_100_ci_low:.2f}, {r.mean_return_first_100_ci_high:.2f})"
        lines.append("| " + " | ".join([*(str(r[k]) for k in keys), str(r.runs), conv, etc, ret]) + " |")
    return "\n".join(lines) + "\n"


COMPARED = ("mean_return_first_100", "success_rate_last_50")


def comparisons(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """Each scheme against ``none`` within every group of the other keys: difference of means of
    each compared metric, its bootstrap 95 % CI and a permutation-test p-value."""
    if "scheme.name" not in runs or "none" not in set(runs["scheme.name"]):
        return pd.DataFrame()
    others = [k for k in keys if k != "scheme.name"]
    rows = []
    for values, g in (runs.groupby(others, sort=True, dropna=False) if others else [((), runs)]):
        base = g[g["scheme.name"] == "none"]
        for scheme, s in g[g["scheme.name"] != "none"].groupby("scheme.name", sort=True):
            for metric in COMPARED:
                rows.append({**dict(zip(others, values if isinstance(values, tuple) else (values,))),
                             "scheme": scheme, "metric": metric, "runs": len(s), "runs_none": len(base),
                             **stats.compare_means(s[metric].to_numpy(float), base[metric].to_numpy(float))})
    return pd.DataFrame(rows)


def comparisons_markdown(table: pd.DataFrame, keys: list[str], title: str) -> str:
    """The comparisons as Markdown."""
    if table.empty:
        return f"## {title}\n\nNo `scheme=none` runs to compare against.\n"
    others = [k for k in keys if k != "scheme.name"]
    head = [*others, "scheme", "metric", "runs (scheme / none)", "difference of means vs none (95 % bootstrap CI)",
            "permutation p"]
    lines = [f"## {title}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table.iterrows():
        lines.append("| " + " | ".join([*(str(r[k]) for k in others), r.scheme, r.metric, f"{r.runs} / {r.runs_none}",
                                        f"{r['diff']:+.3f} ({r.ci_low:+.3f}, {r.ci_high:+.3f})", f"{r.p_value:.4f}"]) + " |")
    return "\n".join(lines) + "\n"
