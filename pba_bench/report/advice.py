"""Advice from an arbitrary reward, compared (``scripts/advice.sh``): Behboudian et al.'s claims, measured.

``python -m pba_bench.report.advice DIR... --out OUT``: one row per (task, advice, learner) over the
complete q_learning / sarsa runs under the folders, the learner read from the scheme (``none``:
the learner alone; ``dpba`` with ``scheme.acts_on=q``: DPBA uncorrected; ``q_plus_phi``: corrected;
``pies``) and the advice from the name of ``scheme.advice_reward``'s function (``*_good``,
``*_bad``). Columns: runs; the share of runs whose final greedy action at the start (the curve's
last ``start_greedy``) is optimal, i.e. within 1e-9 of max_a Q*(start, a) of the env's exact model at
the run's gamma, with a Wilson 95 % CI; mean steps over the last 10 episodes with a bootstrap 95 %
CI. Writes ``table.md``, ``table.csv`` and ``<task>.png``: steps per episode, mean over the
runs with seed < 20 (and a band of one standard error), a panel per advice.
"""

from __future__ import annotations

import functools
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd

import pba_bench  # noqa: F401  (registers the advice envs)
from pba_bench import exact
from pba_bench.envs import tabular
from pba_bench.report import stats, tables
from pba_bench.report.collect import collect

LEARNERS = ("no advice", "DPBA uncorrected", "DPBA corrected", "PIES")
LAST = 10  # episodes whose mean length is the final steps-per-episode
CURVE_SEEDS = 20  # runs with seed < this are the figure's


def learner(row) -> str:
    """The learner of a run, from its scheme: see the module docstring."""
    if row["scheme.name"] == "dpba":
        return LEARNERS[2] if row["scheme.acts_on"] == "q_plus_phi" else LEARNERS[1]
    return LEARNERS[3] if row["scheme.name"] == "pies" else LEARNERS[0]


def advice(row) -> str:
    """"good", "bad", or "none" (no advice reward): the suffix of the advice function's name."""
    if row["scheme.name"] not in ("dpba", "pies"):
        return "none"
    return str(row["scheme.advice_reward"]).rsplit(":", 1)[-1].rsplit("_", 1)[-1]


@functools.lru_cache(maxsize=16)
def optimal_start_actions(env_id: str, gamma: float) -> frozenset[int]:
    """The actions within 1e-9 of max_a Q*(start, a) of the env's exact model (its outcome model)."""
    model = tabular.exact_model(tabular.model_of(gym.make(env_id)))
    q = exact.optimal_q(model, gamma)[model.start]
    return frozenset(int(a) for a in np.flatnonzero(q >= q.max() - 1e-9))


def per_run(dirs: list[Path]) -> tuple[pd.DataFrame, dict]:
    """The runs under ``dirs`` (packed studies below them included) with learner, advice, whether the
    final greedy start action is optimal, and the mean steps over the last ``LAST`` episodes; and
    their curves."""
    col = collect(dirs)
    runs = col.runs[col.runs["run"].isin(col.curves)].copy()
    runs["learner"] = runs.apply(learner, axis=1)
    runs["advice"] = runs.apply(advice, axis=1)
    runs["start_optimal"] = [int(col.curves[r]["start_greedy"].iloc[-1]) in optimal_start_actions(e, float(g))
                             for r, e, g in zip(runs["run"], runs["env.id"], runs["algo.gamma"])]
    runs["steps_last"] = [float(col.curves[r]["length"].iloc[-LAST:].mean()) for r in runs["run"]]
    return runs, col.curves


def _optimal_share(g: pd.DataFrame, _: pd.DataFrame) -> dict:
    k, n = int(g["start_optimal"].sum()), len(g)
    low, high = stats.wilson_interval(k, n)
    return {"start_optimal_pct": 100 * k / n, "optimal_ci_low_pct": 100 * low, "optimal_ci_high_pct": 100 * high}


METRICS = [tables.runs_count, _optimal_share,
           tables.mean_ci("steps_last", ("steps_last_10", "steps_ci_low", "steps_ci_high"))]
KEYS = ["env.id", "advice", "algo.name", "learner"]


def table(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per (task, advice, learning algorithm, learner) (``tables.build`` with ``METRICS``)."""
    order = {name: i for i, name in enumerate(LEARNERS)}
    runs = runs.assign(_rank=runs["learner"].map(order)).sort_values(["env.id", "advice", "algo.name", "_rank"])
    return tables.build(runs, KEYS, METRICS, sort=False)


def markdown(out: pd.DataFrame) -> str:
    """The table as Markdown: intervals beside the values."""
    lines = ["| task | advice | algo | learner | runs | final greedy start action optimal | "
             "steps per episode, last 10 |", "|---|---|---|---|---:|---|---|"]
    for _, r in out.iterrows():
        lines.append(f"| {r['env.id'].split('/')[-1]} | {r['advice']} | {r['algo.name']} | {r['learner']} | {r['runs']} | "
                     f"{r['start_optimal_pct']:.0f} % ({r['optimal_ci_low_pct']:.0f}-{r['optimal_ci_high_pct']:.0f}) | "
                     f"{r['steps_last_10']:.1f} ({r['steps_ci_low']:.1f}-{r['steps_ci_high']:.1f}) |")
    return "\n".join(lines) + "\n"


def plot(runs: pd.DataFrame, curves: dict, env_id: str, path: Path) -> None:
    """Steps per episode of one task: a panel per (algo, advice), a line per learner (the learner
    alone in every panel), mean over seeds < ``CURVE_SEEDS`` with one standard error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mine = runs[(runs["env.id"] == env_id) & (runs["seed"] < CURVE_SEEDS)]
    panels = [(a, adv) for a in sorted(mine["algo.name"].unique()) for adv in ("good", "bad")
              if ((mine["algo.name"] == a) & (mine["advice"] == adv)).any()]
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 3.8), squeeze=False)
    for ax, (algo, adv) in zip(axes[0], panels):
        for i, name in enumerate(LEARNERS):
            group = mine[(mine["algo.name"] == algo) & (mine["learner"] == name) &
                         (mine["advice"].isin([adv, "none"]))]
            if group.empty:
                continue
            lengths = np.stack([curves[r]["length"].to_numpy(float) for r in group["run"]])
            mean, se = lengths.mean(axis=0), lengths.std(axis=0, ddof=1) / np.sqrt(len(lengths))
            x = np.arange(1, lengths.shape[1] + 1)
            ax.plot(x, mean, color=f"C{i}", label=f"{name} ({len(lengths)})")
            ax.fill_between(x, mean - se, mean + se, color=f"C{i}", alpha=0.2)
        ax.set(title=f"{env_id.split('/')[-1]}, {algo}, {adv} advice", xlabel="episode", ylabel="steps per episode",
               yscale="log")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write(dirs: list[Path], out_dir: Path) -> list[Path]:
    """``table.md``, ``table.csv`` and a figure per task into ``out_dir``; the paths written."""
    runs, curves = per_run(dirs)
    out = table(runs)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [out_dir / "table.csv", out_dir / "table.md"]
    out.to_csv(written[0], index=False, lineterminator="\n", float_format="%.6g")
    written[1].write_text(markdown(out))
    for env_id in sorted(runs["env.id"].unique()):
        path = out_dir / f"{env_id.split('/')[-1]}.png"
        plot(runs, curves, env_id, path)
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> None:
    from pba_bench.report.cli import folders_command

    folders_command("python -m pba_bench.report.advice", __doc__, write, argv)


if __name__ == "__main__":
    main()
