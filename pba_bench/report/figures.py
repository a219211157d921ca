"""Figures (matplotlib, Agg): learning curves with bootstrap bands, return vs a swept key, and
performance profiles across tasks."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from pba_bench.report import stats, tables  # noqa: E402


def _name(keys, values) -> str:
    values = values if isinstance(values, tuple) else (values,)
    return ", ".join(f"{k.removesuffix('.name')}={v}" for k, v in zip(keys, values)) or "all"


def curve_bands(runs: pd.DataFrame, curves: dict, keys: list[str]) -> pd.DataFrame:
    """Per group and episode: mean env_return across seeds and its 95 % bootstrap band.

    One vectorised bootstrap per group (seeds x episodes), not one call per episode. Runs
    without a readable curve are left out.
    """
    frames = []
    for values, g in (runs.groupby(keys, sort=True, dropna=False) if keys else [((), runs)]):
        stack = [curves[r]["env_return"].to_numpy(float) for r in g["run"] if r in curves]
        if not stack:
            continue
        n = min(len(c) for c in stack)
        data = np.stack([c[:n] for c in stack])
        low, high = stats.bootstrap_mean_ci(data, stats.BAND_RESAMPLES)
        frames.append(pd.DataFrame({"group": _name(keys, values), "episode": np.arange(1, n + 1),
                                    "mean_env_return": data.mean(axis=0), "ci_low": low, "ci_high": high,
                                    "seeds": len(stack)}))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def plot_curves(panels: dict[str, pd.DataFrame], titles: dict[str, str], path: Path,
                colors: dict[str, str] | None = None) -> None:
    """curves.png: one panel per env, one line per group with its band (``colors``: group -> colour,
    so a group looks the same in every panel)."""
    fig, axes = plt.subplots(1, len(panels), figsize=(7 * len(panels), 4.5), squeeze=False)
    for ax, (env, bands) in zip(axes[0], panels.items()):
        for group, b in bands.groupby("group", sort=False):
            line, = ax.plot(b.episode, b.mean_env_return, label=f"{group} ({b.seeds.iloc[0]} seeds)", lw=1.2,
                            color=(colors or {}).get(group))
            ax.fill_between(b.episode, b.ci_low, b.ci_high, color=line.get_color(), alpha=0.2, lw=0)
        ax.set_xlabel("episode")
        ax.set_ylabel("mean env return (95 % bootstrap band)")
        ax.set_title(titles[env], fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


DIAGNOSTIC = "td_error_abs"  # the diagnostics figure's column: how large the updates' TD errors are


def diagnostic_medians(runs: pd.DataFrame, diagnostics: dict, keys: list[str], column: str = DIAGNOSTIC) -> pd.DataFrame:
    """Per group and episode: the median over runs of a per-episode diagnostic (runs without
    ``diagnostics.csv`` left out), and the number of runs."""
    frames = []
    for values, g in (runs.groupby(keys, sort=True, dropna=False) if keys else [((), runs)]):
        stack = [diagnostics[r][column].to_numpy(float) for r in g["run"] if r in diagnostics and column in diagnostics[r]]
        if not stack:
            continue
        n = min(len(c) for c in stack)
        data = np.stack([c[:n] for c in stack])
        frames.append(pd.DataFrame({"group": _name(keys, values), "episode": np.arange(1, n + 1),
                                    f"median_{column}": np.median(data, axis=0), "runs": len(stack)}))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def plot_diagnostics(panels: dict[str, pd.DataFrame], titles: dict[str, str], path: Path,
                     column: str = DIAGNOSTIC) -> None:
    """diagnostics.png: one panel per env, the median per-episode diagnostic of each group (log scale)."""
    fig, axes = plt.subplots(1, len(panels), figsize=(7 * len(panels), 4.5), squeeze=False)
    for ax, (env, medians) in zip(axes[0], panels.items()):
        for group, m in medians.groupby("group", sort=False):
            ax.plot(m.episode, m[f"median_{column}"], label=f"{group} ({m.runs.iloc[0]} runs)", lw=1.2)
        ax.set_yscale("log")
        ax.set_xlabel("episode")
        ax.set_ylabel(f"median over runs of the episode's mean {column.replace('_abs', ' |.|')}")
        ax.set_title(titles[env], fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# Numeric keys that get a "mean first-100 return vs key" figure when a sweep varies them:
# key -> (axis label, log scale). env.p_jump is the paper's second gridworld figure.
SWEEP_AXES = {"env.p_jump": ("jump success probability p_j", False),
              "algo.lr_actor": ("actor learning rate algo.lr_actor", True)}


def sweep_points(runs: pd.DataFrame, keys: list[str], x_key: str) -> pd.DataFrame:
    """Mean return over the first 100 episodes vs ``x_key``, per group of the other keys, with 95 % CIs.

    The x column is named after the key's last part (``p_jump``, ``lr_actor``).
    """
    x_col = x_key.split(".")[-1]
    others = [k for k in keys if k != x_key]
    rows = []
    early = tables.mean_ci("mean_return_first_100", ("mean_return_first_100", "ci_low", "ci_high"))
    for values, g in (runs.groupby(others, sort=True, dropna=False) if others else [((), runs)]):
        for x, s in g.groupby(x_key, sort=True):
            rows.append({"group": _name(others, values), x_col: x, "runs": len(s), **early(s, runs)})
    return pd.DataFrame(rows)


def plot_sweep(points: pd.DataFrame, x_key: str, title: str, path: Path) -> None:
    """<key>.png: mean first-100 return vs a swept numeric key, one line per group, 95 % CIs."""
    x_col = x_key.split(".")[-1]
    label, log_x = SWEEP_AXES[x_key]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for group, g in points.groupby("group", sort=False):
        yerr = np.vstack([g.mean_return_first_100 - g.ci_low, g.ci_high - g.mean_return_first_100])
        ax.errorbar(g[x_col], g.mean_return_first_100, yerr=np.nan_to_num(yerr), marker="o", capsize=3,
                    label=group)
    if log_x:
        ax.set_xscale("log")
    _finish(fig, ax, label, "mean return, first 100 episodes (95 % CI)", title, path)


def plot_profiles(taus: np.ndarray, lines: dict[str, tuple], colors: dict[str, str], title: str, path: Path) -> None:
    """A performance profile: per scheme (``lines``: scheme -> (share above τ, band low, band high)),
    the share of run × task normalised scores above each τ, with its band."""
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for scheme, (share, low, high) in lines.items():
        ax.plot(taus, share, color=colors[scheme], label=scheme, lw=1.4)
        ax.fill_between(taus, low, high, color=colors[scheme], alpha=0.2, lw=0)
    _finish(fig, ax, "normalised final score τ (0: random policy, 1: threshold)", "fraction of runs with score > τ",
            title, path)


def _finish(fig, ax, xlabel: str, ylabel: str, title: str, path: Path) -> None:
    """One panel's labels, title, legend and grid, then the figure written and closed."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
