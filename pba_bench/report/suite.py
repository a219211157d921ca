"""The suite's one table, its figures and its learning-rate choice (``scripts/suite.sh``).

``python -m pba_bench.report.suite table DIR... --out OUT``: one row per (env id, learner, scheme) over
every complete run under the folders: runs; converged % with a Wilson 95 % CI (the env's rule);
median env steps to the threshold with a bootstrap 95 % CI (a run that never reached it counts as
more than its budget; for several envs stepped together, the summary's ``env_steps_to_converge``,
since their curves do not count the other envs' unfinished episodes);
mean env return over the first quarter of training episodes with a bootstrap 95 % CI; the final
evaluation's mean return (``eval.csv``'s last point) with a bootstrap CI; and each scheme's
two-sided permutation-test p-value against ``none`` (same env and algo) on the first-quarter
return, adjusted for every comparison in the table at once (Benjamini-Hochberg,
``scipy.stats.false_discovery_control``). Writes ``table.md``, ``table.csv`` and one
``<env id>.png`` per env (a panel per algo, a line per scheme).

``python -m pba_bench.report.suite tune DIR --out FILE``: the learning rates (``algo.lr_actor`` and
``algo.lr_critic``, soft-Q's ``algo.lr`` and temperature ``algo.alpha``, or Q-learning's and SARSA's ``algo.lr``) of the ``scheme=none`` runs with the highest mean env return over
all their training episodes, averaged over seeds, as YAML.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as sps

from pba_bench import files, metrics, schemes
from pba_bench.errors import NoRunsError
from pba_bench.envs import registry
from pba_bench.report import figures, stats, tables
from pba_bench.report.collect import Collection, collect
from pba_bench.trainers import registry as algos

ROW_KEYS = ("env_id", "learner", "scheme.name")
SCHEME_ORDER = schemes.NAMES
FIRST_PART = 0.25  # share of the training episodes whose mean return measures early learning


def first_part_return(curve: pd.DataFrame) -> float:
    """Mean env return over the first ``FIRST_PART`` of a run's episodes (at least one)."""
    return metrics.early_return(curve["env_return"].to_numpy(float), max(1, int(len(curve) * FIRST_PART)))


def env_steps_to_converge(curve: pd.DataFrame, episodes_to_converge, n_envs: int = 1,
                          recorded: float = np.nan) -> float:
    """Env steps taken by the end of episode ``episodes_to_converge`` (inf if it never converged):
    the episodes' lengths summed. A run of several envs stepped together (``algo.n_envs`` > 1)
    counts the other envs' unfinished episodes too, which its curve does not say: its summary's
    ``env_steps_to_converge`` (``recorded``) is used, NaN where the summary has none."""
    if episodes_to_converge is None or not np.isfinite(float(episodes_to_converge)):
        return np.inf
    if n_envs > 1:
        return float(recorded)
    return float(curve["length"].to_numpy(np.int64)[:int(episodes_to_converge)].sum())


def per_run(col: Collection) -> pd.DataFrame:
    """The runs with the suite's per-run measures added (runs without a curve left out)."""
    runs = col.runs[col.runs["run"].isin(col.curves)].copy()
    runs["first_part_return"] = [first_part_return(col.curves[r]) for r in runs["run"]]
    n_envs = runs["algo.n_envs"].fillna(1).astype(int) if "algo.n_envs" in runs else pd.Series(1, index=runs.index)
    recorded = runs["env_steps_to_converge"] if "env_steps_to_converge" in runs else pd.Series(np.nan, index=runs.index)
    runs["env_steps_to_converge"] = [env_steps_to_converge(col.curves[r], e, n, s) for r, e, n, s in
                                     zip(runs["run"], runs["episodes_to_converge"], n_envs, recorded.astype(float))]
    if "final_eval_return" not in runs:
        runs["final_eval_return"] = np.nan
    return with_row_keys(runs)


def with_row_keys(runs: pd.DataFrame) -> pd.DataFrame:
    """``runs`` with the table's row keys: ``env_id`` (``env_id``) and ``learner`` (the algo, marked
    ``(zoo)`` under ``algo.preset=zoo``); columns already there are kept."""
    runs = runs.copy()
    if "env_id" not in runs:
        runs["env_id"] = [env_id(r) for _, r in runs.iterrows()]
    if "learner" not in runs:
        preset = runs["algo.preset"] if "algo.preset" in runs else pd.Series("sb3", index=runs.index)
        runs["learner"] = [f"{a} (zoo)" if p == "zoo" else a for a, p in zip(runs["algo.name"], preset)]
    return runs


def env_id(run: pd.Series) -> str:
    """The gymnasium id of a run's env: ``env.id`` for ``env=gym``, else the id its spec makes
    (``env=mountain_car``: MountainCarContinuous-v0)."""
    if "env.id" in run and isinstance(run["env.id"], str):
        return run["env.id"]
    return registry.gym_id(env_config(run))


def env_config(run: pd.Series):
    """A run's env config object, from its row of flattened ``env.*`` keys."""
    env = {k.split(".", 1)[1]: v for k, v in run.items() if k.startswith("env.") and not _missing(v)}
    spec = registry.spec(env["name"])
    fields = spec.schema.__dataclass_fields__
    return spec.schema(**{k: _plain(v, str(fields[k].type)) for k, v in env.items() if k in fields})


def _plain(value, annotation: str):
    """A value of a DataFrame row back to its schema field's type: numpy scalars as Python's, and
    an int field's float (a column with gaps is float) as an int."""
    value = value.item() if isinstance(value, np.generic) else value
    if isinstance(value, float) and value.is_integer() and "int" in annotation and "float" not in annotation:
        return int(value)
    return value


def _missing(value) -> bool:
    return value is None or (isinstance(value, float) and np.isnan(value))


def _order(runs: pd.DataFrame) -> pd.DataFrame:
    rank = {s: i for i, s in enumerate(SCHEME_ORDER)}
    return runs.assign(_rank=runs["scheme.name"].map(rank)).sort_values(["env_id", "learner", "_rank"])


def _budget(g: pd.DataFrame, _: pd.DataFrame) -> dict:
    return {"episodes": int(g["episodes"].max()), "env_steps_median": float(g["env_steps"].median())}


def _threshold(g: pd.DataFrame, _: pd.DataFrame) -> dict:
    steps = g["env_steps_to_converge"].to_numpy(float)
    low, high = stats.bootstrap_median_ci(steps)
    return {"threshold": float(g["converge_threshold"].iloc[0]) if "converge_threshold" in g else np.nan,
            "env_steps_to_threshold_median": metrics.median(steps),
            "env_steps_to_threshold_ci_low": low, "env_steps_to_threshold_ci_high": high}


def _p_vs_none(g: pd.DataFrame, runs: pd.DataFrame) -> dict:
    """Two-sided permutation p of the first-quarter return against ``none`` of the same env and learner."""
    task, learner, scheme = (g[k].iloc[0] for k in ROW_KEYS)
    base = runs[(runs["env_id"] == task) & (runs["learner"] == learner) & (runs["scheme.name"] == schemes.BASELINE)]
    p = (stats.compare_means(g["first_part_return"].to_numpy(float), base["first_part_return"].to_numpy(float))["p_value"]
         if scheme != schemes.BASELINE and len(base) else np.nan)
    return {"p_vs_none": p}


METRICS = [tables.runs_count, _budget, tables.converged_share, _threshold,
           tables.mean_ci("first_part_return", ("first_part_return", "first_part_ci_low", "first_part_ci_high")),
           tables.mean_ci("final_eval_return", ("final_eval_return", "final_eval_ci_low", "final_eval_ci_high"),
                          finite_only=True),
           _p_vs_none]


def table(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per (env id, algo, scheme) of ``per_run``'s runs (``tables.build`` with ``METRICS``);
    see the module docstring."""
    out = tables.build(_order(with_row_keys(runs)), list(ROW_KEYS), METRICS, sort=False)
    out = out.rename(columns=dict(zip(ROW_KEYS, ("env", "algo", "scheme"))))
    tested = out["p_vs_none"].notna()
    out["p_vs_none_adjusted"] = np.nan
    if tested.any():
        out.loc[tested, "p_vs_none_adjusted"] = sps.false_discovery_control(out.loc[tested, "p_vs_none"].to_numpy())
    return out


def _steps(value: float) -> str:
    if np.isnan(value):
        return "n/a"  # several envs stepped together: not countable from the curve
    return "not reached" if not np.isfinite(value) else f"{value:,.0f}"  # most runs never got there


def _steps_ci(r) -> str:
    """The median env steps to the threshold and its bootstrap interval ("not reached" for inf)."""
    if np.isnan(r.env_steps_to_threshold_ci_low) or not np.isfinite(r.env_steps_to_threshold_median):
        return _steps(r.env_steps_to_threshold_median)
    return (f"{_steps(r.env_steps_to_threshold_median)} ({_steps(r.env_steps_to_threshold_ci_low)}–"
            f"{_steps(r.env_steps_to_threshold_ci_high)})")


def markdown(out: pd.DataFrame) -> str:
    """The table as Markdown, one block of rows per env."""
    head = ["env", "algo", "scheme", "runs", "episodes (median env steps)", "converged (95 % Wilson CI)",
            "median env steps to threshold, all runs (95 % CI)", "mean return, first quarter (95 % CI)", "final eval return (95 % CI)",
            "p vs none (BH-adjusted)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in out.iterrows():
        conv = (f"{r.converged_pct:.0f} % ({r.converged_ci_low_pct:.0f}–{r.converged_ci_high_pct:.0f})"
                if np.isfinite(r.converged_pct) else "n/a")
        final = (f"{r.final_eval_return:.4g} ({r.final_eval_ci_low:.4g}, {r.final_eval_ci_high:.4g})"
                 if np.isfinite(r.final_eval_return) else "—")
        p = "—" if not np.isfinite(r.p_vs_none) else f"{r.p_vs_none_adjusted:.3f}"
        lines.append("| " + " | ".join([
            r.env, r.algo, r.scheme, str(r.runs), f"{r.episodes} ({r.env_steps_median:,.0f})", conv,
            _steps_ci(r),
            f"{r.first_part_return:.4g} ({r.first_part_ci_low:.4g}, {r.first_part_ci_high:.4g})", final, p]) + " |")
    return "\n".join(lines) + "\n"


def write_table(dirs: list[Path], out_dir: Path) -> list[Path]:
    """``table.md``, ``table.csv`` and a figure per env for every complete run under ``dirs``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    col = collect(dirs)
    runs = per_run(col)
    out = table(runs)
    files.write_atomic(out_dir / "table.csv", out.to_csv(index=False, lineterminator="\n"))
    files.write_atomic(out_dir / "table.md", markdown(out))
    written = [out_dir / "table.csv", out_dir / "table.md"]
    for env_id, env_runs in _order(runs).groupby("env_id", sort=False):
        panels, titles = {}, {}
        for algo, g in env_runs.groupby("learner", sort=False):
            panels[algo] = figures.curve_bands(g, col.curves, ["scheme.name"])
            titles[algo] = f"{env_id}, {algo} ({len(g)} runs)"
        path = out_dir / f"{env_id}.png"
        figures.plot_curves(panels, titles, path, {f"scheme={s}": f"C{i}" for i, s in enumerate(SCHEME_ORDER)})
        written.append(path)
    return written


def tuning_scores(runs: pd.DataFrame) -> tuple[list[str], pd.DataFrame]:
    """(the learning-rate keys the runs have, one row per candidate: its seed-averaged mean env return
    over all training episodes ``score`` and ``seeds``), from ``scheme=none`` runs of one env and algo
    with a ``mean_return_all`` column; ``ValueError`` if there are none."""
    none = runs[runs["scheme.name"] == schemes.BASELINE]
    tunable = [k for algo in none["algo.name"].unique() for k in algos.spec(algo).tunable_keys]  # the algo's entry
    keys = [k for k in dict.fromkeys(tunable) if k in none and none[k].notna().all()]
    if none.empty or not keys:
        raise ValueError("no scheme=none runs with learning rates to choose from")
    scores = none.groupby(keys)["mean_return_all"].agg(score="mean", seeds="count").reset_index()
    return keys, scores


def write_tuned(dirs: list[Path], out: Path) -> str:
    """Choose the learning rates of the runs under ``dirs`` (the best ``tuning_scores`` candidate;
    ties: the first in sorted order) and write them as YAML, every candidate's score in comments;
    returns the text."""
    col = collect(dirs)
    runs = per_run(col)
    runs["mean_return_all"] = [float(col.curves[r]["env_return"].mean()) for r in runs["run"]]
    keys, scores = tuning_scores(runs)
    best = scores.loc[scores["score"].idxmax()]
    names = [k.split(".", 1)[1] for k in keys]
    lines = ["# " + " ".join(f"{n}={row[k]:g}" for n, k in zip(names, keys))
             + f": mean return {row.score:.4f} ({int(row.seeds)} seeds)" for _, row in scores.iterrows()]
    text = ("# scheme=none only; the highest seed-averaged mean env return over all training episodes wins\n"
            + "\n".join(lines) + "\n" + "".join(f"{n}: {best[k]:g}\n" for n, k in zip(names, keys)))
    files.write_atomic(Path(out), text)
    return text


def main(argv: list[str] | None = None) -> None:
    """``table DIR... --out OUT`` or ``tune DIR... --out FILE`` (see the module docstring)."""
    parser = argparse.ArgumentParser(prog="python -m pba_bench.report.suite", description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("table", "tune"))
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    try:
        if args.what == "table":
            for path in write_table(args.dirs, args.out):
                print(path)
        else:
            print(write_tuned(args.dirs, args.out), end="")
    except NoRunsError as exc:
        print(f"python -m pba_bench.report.suite: error: {exc}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
