"""Sweep reports from files on disk: runs.csv, convergence table, comparisons, figures.

``report(dirs, out_dir)`` is what the sweeper (at the end of a sweep) and ``pba-bench-report`` both call.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from pba_bench import files
from pba_bench.report import figures, tables
from pba_bench.errors import NoRunsError
from pba_bench.report.collect import collect, group_keys

__all__ = ["NoRunsError", "report"]

TITLE_KEYS = ("env.id", "algo.name", "env.p_jump", "env.alias", "env.action_cost", "episodes", "max_env_steps")


def _title(env: str, runs: pd.DataFrame, keys: list[str]) -> str:
    # a step budget's runs end different numbers of episodes: its title gives the budget instead
    shown = [k for k in TITLE_KEYS if not (k == "episodes" and "max_env_steps" in runs and runs["max_env_steps"].notna().any())]
    fixed = [f"{k}={runs[k].iloc[0]}" for k in shown if k in runs and k not in keys and runs[k].notna().all()]
    return f"{env}: " + ", ".join(fixed) + f" ({len(runs)} runs)"


def report(dirs: list[Path], out_dir: Path, seeds: tuple[int, int] | None = None) -> dict:
    """Write the report of every complete training run under ``dirs`` into ``out_dir``.

    Groups are the resolved keys that vary across one env's runs, except the seed; several envs are
    reported side by side. Returns {"outputs": [paths], "problems": [lines], "runs": n}.
    Raises ``NoRunsError`` when there is nothing to report.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    col = collect([Path(d) for d in dirs], seeds)
    written = []

    def save(name: str, text: str) -> None:
        files.write_atomic(out_dir / name, text)
        written.append(out_dir / name)

    varying = {}
    conv_md, conv_csv, comp_md, comp_csv, panels, titles, pj, diag_panels = [], [], [], [], {}, {}, [], {}
    envs = sorted(col.runs["env.name"].unique())
    if len(envs) > 1:
        col.problems.append(f"runs of {len(envs)} envs ({', '.join(envs)}): each is reported on its own")
    for env in envs:
        runs = col.runs[col.runs["env.name"] == env]
        other_envs_keys = [c for c in runs if c.split(".")[0] in {"env", "algo", "scheme"} and runs[c].isna().all()]
        runs = runs.drop(columns=other_envs_keys)
        keys = group_keys(runs)
        varying[env] = keys
        title = _title(env, runs, keys)
        conv = tables.convergence_table(runs, keys)
        conv_md.append(tables.convergence_markdown(conv, keys, title))
        conv_csv.append(conv.assign(**{"env.name": env}))
        comp = tables.comparisons(runs, keys)
        comp_md.append(tables.comparisons_markdown(comp, keys, title))
        if not comp.empty:
            comp_csv.append(comp.assign(**{"env.name": env}))
        bands = figures.curve_bands(runs, col.curves, keys)
        if not bands.empty:
            panels[env], titles[env] = bands.assign(**{"env.name": env}), title
        medians = figures.diagnostic_medians(runs, col.diagnostics, keys)
        if not medians.empty:
            diag_panels[env], titles[env] = medians.assign(**{"env.name": env}), title
        for x_key in figures.SWEEP_AXES:
            if x_key in keys:
                pj.append((env, x_key, figures.sweep_points(runs, keys, x_key), title))

    all_keys = sorted({k for ks in varying.values() for k in ks} | {"env.name", "seed"})
    cols = ["run", *[k for k in all_keys if k in col.runs]]
    summary_cols = [c for c in col.runs.columns if c not in cols and c.split(".")[0] not in {"env", "scheme", "algo"}
                    and c not in {"episodes", "name", "progress", "resume", "task"}]
    save("runs.csv", col.runs[cols + summary_cols].to_csv(index=False, lineterminator="\n"))
    save("convergence_table.md", "# Convergence\n\n" + "\n".join(conv_md))
    save("convergence_table.csv", pd.concat(conv_csv, ignore_index=True).to_csv(index=False, lineterminator="\n"))
    save("comparisons.md", "# Each scheme against none\n\n" + "\n".join(comp_md))
    if comp_csv:
        save("comparisons.csv", pd.concat(comp_csv, ignore_index=True).to_csv(index=False, lineterminator="\n"))
    if panels:
        save("curves.csv", pd.concat(panels.values(), ignore_index=True).to_csv(index=False, lineterminator="\n"))
        figures.plot_curves(panels, titles, out_dir / "curves.png")
        written.append(out_dir / "curves.png")
    if diag_panels:
        save("diagnostics_medians.csv", pd.concat(diag_panels.values(), ignore_index=True).to_csv(index=False, lineterminator="\n"))
        figures.plot_diagnostics(diag_panels, titles, out_dir / "diagnostics.png")
        written.append(out_dir / "diagnostics.png")
    for env, x_key, points, title in pj:
        stem = x_key.split(".")[-1] + ("" if len({e for e, *_ in pj}) == 1 else f"_{env}")
        save(f"{stem}.csv", points.to_csv(index=False, lineterminator="\n"))
        figures.plot_sweep(points, x_key, title, out_dir / f"{stem}.png")
        written.append(out_dir / f"{stem}.png")
    return {"outputs": written, "problems": col.problems, "runs": len(col.runs)}
