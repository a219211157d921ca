"""The RL Zoo check (``scripts/zoo_check.sh``): each tuned learner's final evaluation beside the
number the Zoo publishes for it.

``python -m pba_bench.report.zoo DIR... --out OUT``: one row per (gymnasium id, algo, scheme) over the
complete step-budget runs under the folders: seeds, env steps per run, the mean over seeds of each
run's final evaluation (``final_eval_return``: ``eval_episodes`` deterministic episodes after
training) with the std over seeds and the seeds' minimum and maximum, and the Zoo's published mean
± std (``zoo_benchmark.csv``, from rl-baselines3-zoo's ``benchmark.md``: one trained agent each,
its ± over evaluation episodes, not seeds), and the gap of our mean to theirs in units of our
seeds' std. Writes ``OUT.md`` and ``OUT.csv``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from pba_bench import files
from pba_bench.report.collect import collect
from pba_bench.report.suite import env_id

PUBLISHED = Path(__file__).with_name("zoo_benchmark.csv")
SB3_NAMES = {"sb3_a2c": "a2c", "sb3_ppo": "ppo", "sb3_dqn": "dqn"}


def published() -> pd.DataFrame:
    """The Zoo's published results: algo (its short name), env_id, mean_reward, std_reward, n_timesteps."""
    return pd.read_csv(PUBLISHED, comment="#")


def table(dirs: list[Path]) -> pd.DataFrame:
    """The check's rows (see the module docstring), in the order of the Zoo's published table."""
    runs = collect(dirs).runs
    runs = runs[runs["max_env_steps"].notna()].copy()
    runs["env_id"] = [env_id(r) for _, r in runs.iterrows()]
    runs["algo"] = runs["algo.name"].map(SB3_NAMES)
    rows = []
    for (task, algo, scheme), g in runs.groupby(["env_id", "algo", "scheme.name"], sort=False):
        finals = g["final_eval_return"].to_numpy(float)
        rows.append({"algo": algo, "env_id": task, "scheme": scheme, "seeds": len(g), "env_steps": int(g["env_steps"].iloc[0]),
                     "final_eval_mean": float(finals.mean()), "final_eval_std": float(finals.std(ddof=1))
                     if len(finals) > 1 else float("nan"), "final_eval_min": float(finals.min()),
                     "final_eval_max": float(finals.max()),
                     "per_seed": " ".join(f"{x:.1f}" for x in finals[np.argsort(g["seed"].to_numpy())])})
    ours = pd.DataFrame(rows)
    out = ours.merge(published().rename(columns={"mean_reward": "zoo_mean", "std_reward": "zoo_std",
                                                 "n_timesteps": "zoo_n_timesteps"}), on=["algo", "env_id"], how="left")
    spread = out["final_eval_std"].where(out["final_eval_std"] > 0)
    out["gap_in_seed_stds"] = (out["final_eval_mean"] - out["zoo_mean"]) / spread
    return out.sort_values(["env_id", "algo", "scheme"]).reset_index(drop=True)


def markdown(df: pd.DataFrame) -> str:
    """The table as Markdown, numbers as the docs show them."""
    lines = ["| algo | env | scheme | seeds | env steps | ours: final eval, mean ± std over seeds (min–max) | per seed | "
             "Zoo's published (one agent, ± over episodes; scheme none) |", "|---|---|---|---|---|---|---|---|"]
    for _, r in df.iterrows():
        zoo = "—" if pd.isna(r["zoo_mean"]) else f"{r['zoo_mean']:.1f} ± {r['zoo_std']:.1f}"
        lines.append(f"| {r['algo']} | {r['env_id']} | {r['scheme']} | {r['seeds']} | {r['env_steps']:,} | {r['final_eval_mean']:.1f} ± "
                     f"{r['final_eval_std']:.1f} ({r['final_eval_min']:.1f}–{r['final_eval_max']:.1f}) | "
                     f"{r['per_seed']} | {zoo} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, required=True, help="OUT.md and OUT.csv")
    args = parser.parse_args(argv)
    df = table(args.dirs)
    files.write_atomic(args.out.with_suffix(".csv"), df.to_csv(index=False))
    files.write_atomic(args.out.with_suffix(".md"), markdown(df))
    print(markdown(df), end="")


if __name__ == "__main__":
    main()
