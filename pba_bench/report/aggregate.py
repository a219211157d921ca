"""The suite's answer across tasks, as the field now reports it (Agarwal et al., "Deep RL at the
edge of the statistical precipice", NeurIPS 2021): per learner × scheme, the interquartile mean
(IQM) of min-max normalised final scores with a stratified-bootstrap 95 % interval, the
probability that a scheme's run beats a ``none`` run on a task (averaged over tasks, with its
interval), and a performance profile.

- **Score**: a run's ``final_eval_return`` (its last evaluation point: greedy / mean action, or a
  step-budget run's final evaluation), normalised per task as (score − random) / (threshold −
  random): 0 is a uniform random policy's mean env return over ``RANDOM_EPISODES`` episodes
  (seeded, computed here), 1 the env's convergence threshold, or for an env whose convergence rule
  counts successes (the paper's mountain car) the id's registered ``reward_threshold`` (gym's
  "solved": MountainCarContinuous-v0's 90); a task with neither is left out, named on stderr.
- **Tasks**: a learner's tasks are those on which every scheme it is compared under has runs; each
  task keeps the same number of runs (the smallest seeds first), so the scores form the
  (runs × tasks) matrix of the paper.
- **The statistics are rliable's, computed here with numpy and scipy**: rliable 1.2 needs
  ``arch`` < 8, which does not import beside pandas 3 (``deprecate_kwarg()`` changed), and its
  bootstrap draws from numpy's global generator. So, as ``rliable.metrics`` and
  ``rliable.library`` define them: IQM = ``scipy.stats.trim_mean(scores, 0.25)`` over every run
  and task; P(X > Y) = the mean over tasks of the Mann-Whitney U of X's runs against Y's over
  their product (ties count one half); intervals are percentile intervals of ``REPS`` stratified
  bootstrap replicates (runs resampled with replacement within each task; for P(X > Y), X's and
  Y's runs independently), drawn from ``numpy.random.default_rng(SEED)``, so the same runs give
  the same bytes; the performance profile is the share of all run × task scores above τ, with
  the same bootstrap's bands.

``python -m pba_bench.report.aggregate DIR... --out OUT``: ``OUT/aggregate.csv``, ``.md`` and one
``performance_profile_<learner>.png`` per learner.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from pba_bench import files
from pba_bench.envs import gym_env, registry
from pba_bench.report.collect import collect
from pba_bench.report.suite import SCHEME_ORDER, env_config, per_run
from pba_bench.trainers import evaluation

SEED = 0
REPS = 2000  # bootstrap replicates (rliable's default is 50,000; 2,000 keeps a report to seconds)
RANDOM_EPISODES = 100
TAUS = np.linspace(-0.25, 1.5, 71)  # normalised-score thresholds of the performance profile


def iqm(scores: np.ndarray) -> float:
    """The interquartile mean of a (runs × tasks) matrix: the mean of its middle 50 % of entries."""
    return float(stats.trim_mean(np.asarray(scores, float), 0.25, axis=None))


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) of two (runs × tasks) matrices: per task, the share of (x run, y run) pairs that x
    wins (ties one half), averaged over tasks."""
    per_task = [stats.mannwhitneyu(x[:, t], y[:, t]).statistic / (x.shape[0] * y.shape[0]) for t in range(x.shape[1])]
    return float(np.mean(per_task))


def _resample(rng: np.random.Generator, m: np.ndarray) -> np.ndarray:
    """One stratified bootstrap replicate: each task's runs drawn with replacement."""
    idx = rng.integers(m.shape[0], size=m.shape)
    return np.take_along_axis(m, idx, axis=0)


def interval(fn, *matrices: np.ndarray, reps: int = REPS, seed: int = SEED) -> tuple[float, float]:
    """The 95 % percentile interval of ``fn(*matrices)`` over stratified bootstrap replicates (each
    matrix resampled on its own), from ``default_rng(seed)``."""
    rng = np.random.default_rng(seed)
    values = [fn(*(_resample(rng, m) for m in matrices)) for _ in range(reps)]
    low, high = np.percentile(values, [2.5, 97.5], axis=0)
    return low, high


def profile(scores: np.ndarray, taus: np.ndarray = TAUS) -> np.ndarray:
    """The share of all run × task scores above each τ."""
    return (np.asarray(scores, float).reshape(-1)[None, :] > taus[:, None]).mean(axis=1)


def random_score(env_cfg, episodes: int = RANDOM_EPISODES, seed: int = SEED) -> float:
    """The mean env return of a uniform random policy over ``episodes`` episodes of the env (the
    evaluation envs' seeds of run ``seed``; actions from ``default_rng(seed)``)."""
    space = registry.spaces(env_cfg)[1]
    rng = np.random.default_rng(seed)

    def act(obs: np.ndarray) -> np.ndarray:
        n = len(obs)
        if type(space).__name__ == "Discrete":
            return rng.integers(space.n, size=n)
        return rng.uniform(space.low, space.high, size=(n, *space.shape)).astype(space.dtype)

    return float(evaluation.run_episodes(env_cfg, act, seed, episodes)["return"].mean())


def top_score(runs_of_task: pd.DataFrame) -> float:
    """A task's score of 1: its runs' convergence threshold, else its gymnasium id's registered
    ``reward_threshold``, else NaN."""
    if "converge_threshold" in runs_of_task:
        threshold = pd.to_numeric(runs_of_task["converge_threshold"], errors="coerce").to_numpy(float)
        if np.isfinite(threshold).any():
            return float(threshold[np.isfinite(threshold)][0])
    registered = gym_env.registered(runs_of_task["env_id"].iloc[0]).reward_threshold
    return np.nan if registered is None else float(registered)


def normalised_scores(runs: pd.DataFrame) -> pd.DataFrame:
    """``runs`` (``suite.per_run``'s) with ``random_score``, ``top_score`` and ``normalised``
    columns: each run's final evaluation on its task's random-to-threshold scale; runs without a
    final evaluation, and tasks without a top score, left out."""
    runs = runs[np.isfinite(runs["final_eval_return"].to_numpy(float))].copy()
    randoms, tops = {}, {}
    for task, g in runs.groupby("env_id", sort=False):
        tops[task] = top_score(g)
        if np.isfinite(tops[task]):
            randoms[task] = random_score(env_config(g.iloc[0]))
        else:
            print(f"aggregate: {task} left out: no convergence threshold and no registered reward_threshold",
                  file=sys.stderr)
    runs = runs[runs["env_id"].isin(randoms)].copy()
    runs["random_score"] = runs["env_id"].map(randoms)
    runs["top_score"] = runs["env_id"].map(tops)
    runs["normalised"] = (runs["final_eval_return"] - runs["random_score"]) / (runs["top_score"] - runs["random_score"])
    return runs


def score_matrices(runs: pd.DataFrame, learner: str) -> tuple[dict[str, np.ndarray], list[str]]:
    """{scheme: (runs × tasks) normalised scores} of one learner and its tasks (see the module docstring)."""
    g = runs[runs["learner"] == learner]
    schemes = [s for s in SCHEME_ORDER if s in set(g["scheme.name"])]
    tasks = [t for t in sorted(g["env_id"].unique()) if all(((g["env_id"] == t) & (g["scheme.name"] == s)).any()
                                                              for s in schemes)]
    k = min(int(((g["env_id"] == t) & (g["scheme.name"] == s)).sum()) for t in tasks for s in schemes) if tasks else 0
    out = {}
    for s in schemes:
        cols = [g[(g["env_id"] == t) & (g["scheme.name"] == s)].sort_values("seed")["normalised"].to_numpy(float)[:k]
                for t in tasks]
        out[s] = np.stack(cols, axis=1) if cols else np.zeros((0, 0))
    return out, tasks


def aggregate(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per (learner, scheme) with ≥ 2 tasks: tasks, runs per task, IQM and its interval,
    and (schemes other than none) P(scheme > none) and its interval."""
    rows = []
    for learner in sorted(runs["learner"].unique()):
        scores, tasks = score_matrices(runs, learner)
        if len(tasks) < 2 or not scores:
            continue
        for s, m in scores.items():
            low, high = interval(iqm, m)
            row = {"learner": learner, "scheme": s, "tasks": " ".join(tasks), "runs_per_task": m.shape[0],
                   "iqm": iqm(m), "iqm_ci_low": float(low), "iqm_ci_high": float(high),
                   "p_improvement_over_none": np.nan, "p_improvement_ci_low": np.nan, "p_improvement_ci_high": np.nan}
            if s != "none" and "none" in scores:
                low, high = interval(probability_of_improvement, m, scores["none"])
                row.update(p_improvement_over_none=probability_of_improvement(m, scores["none"]),
                           p_improvement_ci_low=float(low), p_improvement_ci_high=float(high))
            rows.append(row)
    return pd.DataFrame(rows)


def markdown(df: pd.DataFrame) -> str:
    """The aggregate as Markdown."""
    lines = ["| learner | scheme | tasks × runs | IQM of normalised final score (95 % CI) | P(scheme > none) (95 % CI) |",
             "|---|---|---|---|---|"]
    for _, r in df.iterrows():
        poi = "—" if not np.isfinite(r.p_improvement_over_none) else \
            f"{r.p_improvement_over_none:.2f} ({r.p_improvement_ci_low:.2f}–{r.p_improvement_ci_high:.2f})"
        lines.append(f"| {r.learner} | {r.scheme} | {len(r.tasks.split())} × {r.runs_per_task} | {r.iqm:.2f} "
                     f"({r.iqm_ci_low:.2f}–{r.iqm_ci_high:.2f}) | {poi} |")
    return "\n".join(lines) + "\n"


def plot_profiles(runs: pd.DataFrame, learner: str, path: Path) -> None:
    """The performance profile of one learner's schemes: the share of its run × task scores above
    τ, with the stratified bootstrap's 95 % band."""
    from pba_bench.report import figures

    scores, tasks = score_matrices(runs, learner)
    lines = {s: (profile(m), *interval(profile, m)) for s, m in scores.items()}
    colors = {s: f"C{SCHEME_ORDER.index(s)}" for s in scores}
    figures.plot_profiles(TAUS, lines, colors, f"{learner}: {len(tasks)} tasks × "
                          f"{next(iter(scores.values())).shape[0]} runs ({', '.join(tasks)})", path)


def write(dirs: list[Path], out_dir: Path) -> list[Path]:
    """``aggregate.csv``, ``aggregate.md`` and the profiles for every complete run under ``dirs``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs = normalised_scores(per_run(collect(dirs)))
    df = aggregate(runs)
    files.write_atomic(out_dir / "aggregate.csv", df.to_csv(index=False, lineterminator="\n"))
    files.write_atomic(out_dir / "aggregate.md", markdown(df))
    written = [out_dir / "aggregate.csv", out_dir / "aggregate.md"]
    for learner in df["learner"].unique() if len(df) else ():
        path = out_dir / f"performance_profile_{learner.replace(' ', '_').replace('(', '').replace(')', '')}.png"
        plot_profiles(runs, learner, path)
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> None:
    from pba_bench.report.cli import folders_command

    folders_command("python -m pba_bench.report.aggregate", __doc__, write, argv)


if __name__ == "__main__":
    main()
