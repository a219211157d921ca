"""What a trainer returns for one run."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pba_bench.envs import registry

# curve.csv columns after ``episode``: every env's, then the env's own (its spec's episode_stats).
# reached_goal: the episode ended by termination (not by the time limit).
CURVE_COLUMNS = ("env_return", "shaped_return", "length", "reached_goal")


def columns_for(env_name: str) -> tuple[str, ...]:
    """The curve columns (after ``episode``) that every trainer writes for an env."""
    return CURVE_COLUMNS + registry.spec(env_name).episode_stats.columns


_DTYPES = {"reached_goal": np.bool_, "length": np.int64}  # every other column is float64


def zero_curve(episodes: int) -> dict[str, np.ndarray]:
    """Preallocated ``CURVE_COLUMNS`` arrays of ``episodes`` rows, for loops that fill them in place."""
    return {k: np.zeros(episodes, dtype=_DTYPES.get(k, np.float64)) for k in CURVE_COLUMNS}


def set_row(curve: dict[str, np.ndarray], episode: int, env_return: float, shaped_return: float, length: int,
            reached_goal: bool) -> None:
    """Fill row ``episode`` of a ``zero_curve`` (what the compiled loops write in place)."""
    curve["env_return"][episode] = env_return
    curve["shaped_return"][episode] = shaped_return
    curve["length"][episode] = length
    curve["reached_goal"][episode] = reached_goal


def empty_curve(columns: tuple[str, ...]) -> dict[str, list]:
    """One empty list per column, for trainers that append a row per finished episode."""
    return {k: [] for k in columns}


def curve_arrays(lists: dict[str, list]) -> dict[str, np.ndarray]:
    """Per-column lists -> the curve's arrays, with the same dtypes as ``zero_curve``."""
    return {k: np.asarray(v, dtype=_DTYPES.get(k, np.float64)) for k, v in lists.items()}


@dataclass
class RunResult:
    """Per-episode curve columns (in file order), env steps taken, final parameters and a status.

    ``status`` is ``"ok"`` or ``"diverged"`` (a non-finite loss or value stopped training);
    ``evaluation`` the evaluation points' columns (``pba_bench.trainers.evaluation``), None without;
    ``extra_columns`` the curve's columns beyond ``columns_for(env)`` (a user's learner's own);
    ``diagnostics`` per-episode means of what the updates computed (``pba_bench.trainers.diagnostics``),
    None where a learner records none; ``saved`` the files of a learner that saves its policy itself
    (SB3's ``model.zip``; None: ``params`` are the saved policy); ``snapshots`` the saved-policy
    content at episode counts (``save_every``); ``diverged_at`` the episode and step (1-based) of a
    diverged run's first non-finite update; ``episode_end_steps`` the training env steps (summed over
    the envs) done when each curve row's episode ended, from a trainer that steps several envs
    together (its rows' lengths do not count the other envs' unfinished episodes); None where the
    lengths' running sum is that count.
    """

    curve: dict[str, np.ndarray]
    env_steps: int
    params: dict[str, np.ndarray] = field(default_factory=dict)
    status: str = "ok"
    evaluation: dict[str, np.ndarray] | None = None
    extra_columns: tuple[str, ...] = ()
    diagnostics: dict[str, np.ndarray] | None = None
    saved: dict[str, bytes] | None = None
    snapshots: dict[int, dict] = field(default_factory=dict)
    diverged_at: dict | None = None
    episode_end_steps: np.ndarray | None = None
