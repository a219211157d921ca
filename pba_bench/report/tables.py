"""Per-group tables from a list of metrics (``build``): the sweep report's convergence table (Table 1
on mountain car), the suite's table (``pba_bench.report.suite``), and scheme-vs-none comparisons."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd

from pba_bench import metrics
from pba_bench.report import stats, verdict


def _label(keys: list[str], values) -> str:
    values = values if isinstance(values, tuple) else (values,)
    return ", ".join(f"{k}={v}" for k, v in zip(keys, values)) or "all runs"


# A metric is one part of a table row: metric(group, runs) -> {column: value}, from the group's
# runs (one row each: config keys + summary, and any per-run measures) and all the runs of the
# table (for comparisons against a baseline). ``build`` makes every report's tables from a list.
Metric = Callable[[pd.DataFrame, pd.DataFrame], dict]


def build(runs: pd.DataFrame, keys: list[str], metrics: list[Metric], sort: bool = True) -> pd.DataFrame:
    """One row per group of ``runs`` by ``keys`` (all runs when there are none): the keys' values,
    then each metric's columns in order. ``sort=False`` keeps the groups in the runs' order."""
    rows = []
    for values, g in (runs.groupby(keys, sort=sort, dropna=False) if keys else [((), runs)]):
        row = dict(zip(keys, values if isinstance(values, tuple) else (values,)))
        for metric in metrics:
            row.update(metric(g, runs))
        rows.append(row)
    return pd.DataFrame(rows)


def runs_count(g: pd.DataFrame, _: pd.DataFrame) -> dict:
    """``runs``: how many runs the group holds."""
    return {"runs": len(g)}


def converged(g: pd.DataFrame, _: pd.DataFrame) -> dict:
    """``converged`` (count), then ``converged_share``'s columns."""
    return {"converged": int(g["converged"].dropna().astype(bool).sum()), **converged_share(g, _)}


def converged_share(g: pd.DataFrame, _: pd.DataFrame) -> dict:
    """``converged_pct`` with a Wilson 95 % CI. Runs of an env without a convergence rule
    (``converged: null``) have no verdict: a group of only those has NaN."""
    verdicts = g["converged"].dropna()
    k = int(verdicts.astype(bool).sum())
    low, high = stats.wilson_interval(k, len(verdicts)) if len(verdicts) else (np.nan, np.nan)
    return {"converged_pct": 100 * k / len(verdicts) if len(verdicts) else np.nan,
            "converged_ci_low_pct": 100 * low, "converged_ci_high_pct": 100 * high}


def episodes_to_converge(g: pd.DataFrame, _: pd.DataFrame) -> dict:
    """Median and quartiles of the episodes to converge over all the group's runs by
    ``metrics.QUANTILE_RULE`` (a run that never converged is +inf: "> its episodes"), and the
    group's episode budget."""
    q25, med, q75 = metrics.quantiles(g["episodes_to_converge"].to_numpy(object), [0.25, 0.5, 0.75])
    return {"episodes_to_converge_median": med, "episodes_to_converge_q25": q25, "episodes_to_converge_q75": q75,
            "episodes": int(g["episodes"].max())}


def mean_ci(column: str, names: tuple[str, str, str] | None = None, finite_only: bool = False) -> Metric:
    """The group's mean of a per-run column with a 95 % bootstrap CI, as ``names`` (mean, low, high;
    default ``column``, ``column_ci_low``, ``column_ci_high``); ``finite_only``: no CI unless every
    value is finite."""
    mean, low, high = names or (column, f"{column}_ci_low", f"{column}_ci_high")

    def metric(g: pd.DataFrame, _: pd.DataFrame) -> dict:
        values = g[column].to_numpy(float)
        ci = (np.nan, np.nan) if finite_only and not np.isfinite(values).all() else stats.bootstrap_mean_ci(values)
        return {mean: float(values.mean()), low: ci[0], high: ci[1]}

    return metric


EARLY_RETURN = mean_ci("mean_return_first_100")  # the sweep report's early-learning measure


def convergence_table(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """Per group: runs, % converged with a Wilson 95 % CI, episodes to converge (median, IQR; a run
    that never converged counts as more than its episodes), mean return over the first 100 episodes
    with a bootstrap 95 % CI."""
    return build(runs, keys, [runs_count, converged, episodes_to_converge, EARLY_RETURN])


def episodes_text(value: float, episodes: int) -> str:
    """An episode count as a table shows it: "> episodes" for a censored (+inf) one."""
    return f"> {episodes}" if not np.isfinite(value) else f"{value:g}"


# The column's header says what it is: every run counted, a non-converged one as "> budget".
ETC_HEADER = "episodes to converge, all runs: median [IQR] (never converged: > budget; Hyndman-Fan type 2)"


def convergence_markdown(table: pd.DataFrame, keys: list[str], title: str) -> str:
    """The convergence table as Markdown."""
    head = [*keys, "runs", "converged (95 % Wilson CI)", ETC_HEADER,
            "mean return, first 100 episodes (95 % bootstrap CI)"]
    lines = [f"## {title}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table.iterrows():
        conv = (f"{r.converged_pct:.0f} % ({r.converged_ci_low_pct:.0f}–{r.converged_ci_high_pct:.0f} %)"
                if np.isfinite(r.converged_pct) else "n/a (the env has no threshold)")
        etc = (f"{episodes_text(r.episodes_to_converge_median, r.episodes)} "
               f"[{episodes_text(r.episodes_to_converge_q25, r.episodes)}, {episodes_text(r.episodes_to_converge_q75, r.episodes)}]")
        ret = f"{r.mean_return_first_100:.2f} ({r.mean_return_first_100_ci_low:.2f}, {r.mean_return_first_100_ci_high:.2f})"
        lines.append("| " + " | ".join([*(str(r[k]) for k in keys), str(r.runs), conv, etc, ret]) + " |")
    return "\n".join(lines) + "\n"


COMPARED = ("mean_return_first_100", "success_rate_last_50")


def comparisons(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """Each scheme against ``none`` within every group of the other keys: difference of means of
    each compared metric, its bootstrap 95 % CI, a permutation-test p-value and that p adjusted over
    every test of the table at once (Benjamini-Hochberg, ``p_value_bh``)."""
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
    out = pd.DataFrame(rows)
    if not out.empty:
        out["p_value_bh"] = verdict.bh(out["p_value"])
    return out


def comparisons_markdown(table: pd.DataFrame, keys: list[str], title: str) -> str:
    """The comparisons as Markdown."""
    if table.empty:
        return f"## {title}\n\nNo `scheme=none` runs to compare against.\n"
    others = [k for k in keys if k != "scheme.name"]
    head = [*others, "scheme", "metric", "runs (scheme / none)", "difference of means vs none (95 % bootstrap CI)",
            "permutation p", f"p, BH-adjusted over the table's {int(table['p_value'].notna().sum())} tests"]
    lines = [f"## {title}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table.iterrows():
        lines.append("| " + " | ".join([*(str(r[k]) for k in others), r.scheme, r.metric, f"{r.runs} / {r.runs_none}",
                                        verdict.bold_if_significant(f"{r['diff']:+.3f}", r.p_value_bh) + f" ({r.ci_low:+.3f}, {r.ci_high:+.3f})",
                                        f"{r.p_value:.4f}", f"{r.p_value_bh:.4f}"]) + " |")
    return "\n".join(lines) + "\n"
