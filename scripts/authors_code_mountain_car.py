"""The authors' mountain-car notebook as Table 1's second anchor: the printout check, Table 1 under
``setting=authors_code env=mountain_car``, and the ablation both ways.

    python scripts/authors_code_mountain_car.py                 # into outputs/authors_code/mountain_car/
    python scripts/authors_code_mountain_car.py --tables-only   # rebuild the tables from the runs
    python scripts/authors_code_mountain_car.py --check-resume  # each committed sweep resumes as complete

Every sweep is an ordinary ``pba-bench -m`` multirun (resumable: rerunning trains only what is
missing). The notebook's own printed episodes are ``notebook_printout.csv`` (made by
``scripts/notebook_printout.py`` from the notebook). Then ``printout.md``/``.csv``, ``printout_summary.csv``
(each measure's verdict) and
``table1.md``/``.csv``, ``ablation.md``/``.csv`` (a: from paper_text, one switch on) and
``ablation_off.md``/``.csv`` (b: from authors_code, one switch off) are written, and the MANIFEST.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as sps

import study  # noqa: E402  (beside this script)
from pba_bench import metrics
from pba_bench.report import stats, tables, verdict
from pba_bench.report.collect import collect

ROOT = Path(__file__).resolve().parents[1]
AUTHORS = ["setting=authors_code", "env=mountain_car"]
PRINTOUT_SEEDS = "seed=0-49"
TABLE1_SEEDS = "seed=0-9"  # the paper's count
SCHEMES = "scheme=none,pbrs,ahead,back"
PAPER_TEXT = ROOT / "outputs/paper/mountain_car"  # Table 1 under setting=paper_text (30 seeds)
PAPER = {"none": 10, "pbrs": 20, "ahead": 40, "back": 100}  # the paper's Table 1, % of 10 runs converged
# Ablation (a): from setting=paper_text, each difference switched on alone (the authors' value), for
# each scheme it can act on. The baseline cell is outputs/paper/mountain_car's same seeds. 64-wide
# networks except the architecture switch, whose 400-wide critic costs 13x an agent-step: 10 seeds
# and no PBRS there, 20 seeds elsewhere.
SWITCHES = {
    "architecture": (["algo.actor_hidden=[40,40]", "algo.critic_hidden=[400,400]"], "none,ahead,back", "0-9"),
    "activation": (["algo.activation=elu"], "none,pbrs,ahead,back", "0-19"),
    "init": (["algo.init=glorot_zero_bias"], "none,pbrs,ahead,back", "0-19"),
    "input_scaling": (["algo.input_scaling=standardize"], "none,pbrs,ahead,back", "0-19"),
    "truncation": (["algo.truncation=terminal"], "none,pbrs,ahead,back", "0-19"),
    "log_prob": (["algo.log_prob=clipped_density"], "none,pbrs,ahead,back", "0-19"),
    "lookback_addback": (["algo.lookback_addback=true"], "back", "0-19"),
    "adam": (["algo.adam=tf"], "none,pbrs,ahead,back", "0-19"),
    "critic_loss": (["algo.critic_loss=squared"], "none,pbrs,ahead,back", "0-19"),
    "potential": (["scheme.action_potential=pba_bench.paper_potentials:mountain_car_authors_pba"], "ahead,back", "0-19"),
}
# Ablation (b): from setting=authors_code, one difference switched back to paper_text's value, 10
# seeds (table1/'s seeds are the baseline). Every cell but the architecture's runs the 400-wide
# critic (~3,500 agent-steps/s on 2 cores, a failing run 250 x 999 of them), so (b) holds the
# switches that (a) found to move something (init, input scaling, the potential; the activation,
# which moved only look-back's speed, for look-back alone) or that act on look-back's speed (the
# add-back); truncation, log-prob, Adam and the critic loss, which (a) could not tell from noise on
# any scheme, are left out, as is PBRS (the same networks as none).
PAPER_POTENTIAL = "pba_bench.paper_potentials:mountain_car_pba"
SWITCHES_OFF = {
    "architecture": (["algo.actor_hidden=null", "algo.critic_hidden=null"], "none,ahead,back"),
    "init": (["algo.init=torch_default"], "none,ahead,back"),
    "input_scaling": (["algo.input_scaling=env"], "none,ahead,back"),
    "potential": ([f"scheme.action_potential={PAPER_POTENTIAL}"], "ahead,back"),
    "activation": (["algo.activation=tanh"], "back"),
    "lookback_addback": (["algo.lookback_addback=false"], "back"),
}
OFF_SEEDS = "0-9"  # table1/'s seeds: the baseline
SUBDIR = "hydra.sweep.subdir=${scheme.name}_seed${seed}"
WINDOW, MIN_SUCCESSES = 10, 8  # env=mountain_car's convergence rule
SOLVED_WINDOW, SOLVED_MEAN = 100, 90.0  # gym's: a mean of 100 consecutive episodes >= 90


def sweep(out: Path, overrides: list[str], check_resume: bool) -> None:
    """One of this study's sweeps (``study.sweep``), run folders named by scheme and seed."""
    study.sweep(out, overrides, SUBDIR, check_resume)


def per_run(curves: dict[object, pd.DataFrame]) -> pd.DataFrame:
    """Per run, from its curve: goal episodes, first-100 mean return, episodes to converge by the
    env's rule (NaN: never), gym's solved rule, the last episode's return."""
    rows = []
    for run, c in curves.items():
        ret, goal = c.env_return.to_numpy(float), c.reached_goal.to_numpy(bool)
        n = metrics.episodes_to_converge_by_successes(goal, WINDOW, MIN_SUCCESSES)
        trailing = np.convolve(ret, np.ones(SOLVED_WINDOW) / SOLVED_WINDOW, mode="valid")
        rows.append({"run": run, "goal_episodes": int(goal.sum()), "first100": metrics.early_return(ret, 100),
                     "episodes_to_converge": np.nan if n is None else n, "converged": n is not None,
                     "solved": bool((trailing >= SOLVED_MEAN).any()), "last_return": ret[-1]})
    return pd.DataFrame(rows)


def ours(folder: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(runs with their config columns, per-run measures) of a sweep folder."""
    col = collect([folder])
    measures = per_run({r: col.curves[r] for r in col.runs.run})
    return col.runs, measures.merge(col.runs[["run", "seed", "scheme.name"]], on="run")


def printout(out: Path) -> tuple[str, pd.DataFrame]:
    notebook = pd.read_csv(out / "notebook_printout.csv")
    theirs = per_run({run: g for run, g in notebook.groupby("run")}).assign(source="notebook (10 printed runs)")
    _, mine = ours(out / "printout")
    mine = mine.sort_values("seed").assign(source=f"ours ({len(mine)} seeds)")
    both = pd.concat([theirs, mine], ignore_index=True)
    lines = ["# The authors' mountain-car printout, rerun", "",
             f"`setting=authors_code env=mountain_car scheme=back`, seeds {mine.seed.min()}-{mine.seed.max()} x 250 "
             "episodes, beside the notebook's 10 printed runs (look-back, 250 episodes each; "
             "`notebook_printout.csv`). Converged: the goal in >= 8 of the last 10 episodes from then on; "
             "solved: gym's rule, a mean of 100 consecutive episodes >= 90. Episodes to converge over all runs "
             f"({metrics.QUANTILE_RULE}; never: > 250). Verdict per measure (`pba_bench.report.verdict`): the "
             "notebook's value outside our 95 % interval: disagree; inside an interval at most 10 % of the "
             "value wide: agree; inside a wider one: inconclusive. The printout: disagree if any measure does.", "",
             "| measure | notebook: centre (per run) | ours: centre (95 % CI) | two-sided Mann-Whitney U p | "
             "ours: disjoint 10-seed groups, min–max | verdict |", "|---|---|---|---|---|---|"]
    said, summary = [], []
    for key, label in [("goal_episodes", "goal episodes of 250, mean"), ("first100", "mean return, first 100 episodes"),
                       ("episodes_to_converge", "episodes to converge, all runs, median"),
                       ("last_return", "last episode's return, mean")]:
        a = theirs[key].to_numpy(float)
        b = mine[key].to_numpy(float)
        if key == "episodes_to_converge":
            centre_a, centre_b = metrics.median(a), metrics.median(b)
            tens = np.array([metrics.median(t) for t in b[: len(b) // 10 * 10].reshape(-1, 10)])
            lo, hi = stats.bootstrap_median_ci(metrics.censored(b))
            a, b = np.nan_to_num(a, nan=251.0), np.nan_to_num(b, nan=251.0)  # never: after the budget, for ranks
        else:
            centre_a, centre_b = a.mean(), b.mean()
            tens = b[: len(b) // 10 * 10].reshape(-1, 10).mean(axis=1)
            lo, hi = stats.bootstrap_mean_ci(b)
        ci = f" ({tables.episodes_text(lo, 250) if key == 'episodes_to_converge' else f'{lo:.1f}'}, " \
             f"{tables.episodes_text(hi, 250) if key == 'episodes_to_converge' else f'{hi:.1f}'})"
        said.append(verdict.verdict(centre_a, lo, hi, verdict.RETURN_MARGIN_SHARE * abs(centre_a)))
        summary.append({"measure": key, "printed": centre_a, "ours": centre_b, "ci_low": lo, "ci_high": hi,
                        "mann_whitney_p": None, "ten_seed_min": tens.min(), "ten_seed_max": tens.max(),
                        "margin": verdict.RETURN_MARGIN_SHARE * abs(centre_a), "verdict": said[-1]})
        p = sps.mannwhitneyu(a, b, alternative="two-sided").pvalue
        summary[-1]["mann_whitney_p"] = p
        each = ", ".join(f"{v:.0f}" if key in ("goal_episodes", "episodes_to_converge") else f"{v:.1f}" for v in a)
        lines.append(f"| {label} | {centre_a:.1f} ({each}) "
                     f"| {centre_b:.1f}{ci} | {p:.3f} | {tens.min():.1f}–{tens.max():.1f} | {said[-1]} |")
    for key, label in [("solved", "solved (gym's rule)"), ("converged", "converged (our rule)")]:
        lines.append(f"| {label} | {int(theirs[key].sum())} of {len(theirs)} | {int(mine[key].sum())} of {len(mine)} "
                     f"| — | — | — |")
    lines += ["", f"Verdict on the printout: **{verdict.combined(said)}**."]
    goal_share = 100 * mine.goal_episodes.sum() / (250 * len(mine))
    summary.append({"measure": "goal_share_pct", "printed": 100 * theirs.goal_episodes.sum() / 2500,
                    "ours": goal_share, "verdict": verdict.combined(said)})
    pd.DataFrame(summary).to_csv(out / "printout_summary.csv", index=False)
    goal_share = 100 * mine.goal_episodes.sum() / (250 * len(mine))
    lines += ["", f"All episodes: the notebook reached the goal in {100 * theirs.goal_episodes.sum() / 2500:.1f} % "
              f"of its 2,500, ours in {goal_share:.1f} % of {250 * len(mine):,}.", ""]
    return "\n".join(lines), both


def table1(out: Path) -> tuple[str, pd.DataFrame]:
    rows = []
    for label, folder in [("paper_text", PAPER_TEXT), ("authors_code", out / "table1")]:
        _, m = ours(folder)
        for scheme, g in m.groupby("scheme.name"):
            n = len(g)
            conv, solved = int(g.converged.sum()), int(g.solved.sum())
            (clo, chi), (slo, shi) = stats.wilson_interval(conv, n), stats.wilson_interval(solved, n)
            rows.append({"setting": label, "scheme": scheme, "runs": n, "converged_pct": 100 * conv / n,
                         "converged_ci_low": 100 * clo, "converged_ci_high": 100 * chi,
                         "solved_pct": 100 * solved / n, "solved_ci_low": 100 * slo, "solved_ci_high": 100 * shi,
                         **dict(zip(("episodes_to_converge_q25", "episodes_to_converge_median",
                                     "episodes_to_converge_q75"), metrics.quantiles(g.episodes_to_converge, [.25, .5, .75]))),
                         "first100": g.first100.mean(),
                         "verdict": verdict.verdict(PAPER[scheme], 100 * clo, 100 * chi, verdict.SHARE_MARGIN_POINTS)})
    table = pd.DataFrame(rows)
    lines = ["# Table 1 under the authors' settings", "",
             "Mountain car, 250 episodes; converged: the goal in >= 8 of the last 10 episodes from then on; "
             "solved: gym's rule (a mean of 100 consecutive episodes >= 90). `paper_text`: "
             "`outputs/paper/mountain_car`; `authors_code`: `table1/` here (95 % Wilson intervals). Episodes to "
             f"converge over all seeds ({metrics.QUANTILE_RULE}; never: > 250). Verdict "
             "(`pba_bench.report.verdict`): the paper's share outside our interval: disagree; inside one at most "
             f"{verdict.SHARE_MARGIN_POINTS:g} points wide: agree; inside a wider one: inconclusive.", "",
             "| scheme | paper (10 runs) | `paper_text`: converged | verdict | `authors_code`: converged | verdict | "
             "`authors_code`: solved | `authors_code`: episodes to converge, all seeds: median [IQR] | "
             "`authors_code`: first-100 return |",
             "|---|---|---|---|---|---|---|---|---|"]
    t = table.set_index(["setting", "scheme"])
    for scheme in ("none", "pbrs", "ahead", "back"):
        p, a = t.loc[("paper_text", scheme)], t.loc[("authors_code", scheme)]
        med = (f"{tables.episodes_text(a.episodes_to_converge_median, 250)} [{tables.episodes_text(a.episodes_to_converge_q25, 250)}, "
               f"{tables.episodes_text(a.episodes_to_converge_q75, 250)}]")
        lines.append(f"| {scheme} | {PAPER[scheme]} % | {p.converged_pct:.0f} % of {p.runs:.0f} "
                     f"({p.converged_ci_low:.0f}–{p.converged_ci_high:.0f}) | {p.verdict} | {a.converged_pct:.0f} % of {a.runs:.0f} "
                     f"({a.converged_ci_low:.0f}–{a.converged_ci_high:.0f}) | {a.verdict} | {a.solved_pct:.0f} % "
                     f"({a.solved_ci_low:.0f}–{a.solved_ci_high:.0f}) | {med} | {a.first100:.1f} |")
    return "\n".join(lines) + "\n", table


def ablation(out: Path, base_folder: Path, cells: dict[str, tuple[str, str]], title: str,
             baseline: str) -> tuple[str, pd.DataFrame]:
    """Each switch's cell (``cells``: switch -> (its folder, its seeds)) against ``base_folder``'s
    runs of the same seeds: converged % (our rule and gym's), its difference with a bootstrap CI
    and permutation p, and the median episodes to converge."""
    _, base = ours(base_folder)
    rows = []
    for switch, (folder, seeds) in cells.items():
        _, cell = ours(out / "ablation" / folder)
        for scheme, c in cell.groupby("scheme.name"):
            b = base[(base["scheme.name"] == scheme) & base.seed.isin(c.seed)]
            d = stats.compare_means(c.converged.astype(float), b.converged.astype(float))
            rows.append({"switched": switch, "scheme": scheme, "seeds": seeds, "runs": len(c),
                         "converged_pct": 100 * c.converged.mean(), "baseline_converged_pct": 100 * b.converged.mean(),
                         "d_converged_pct": 100 * d["diff"], "d_ci_low": 100 * d["ci_low"],
                         "d_ci_high": 100 * d["ci_high"], "p_value": d["p_value"],
                         "solved_pct": 100 * c.solved.mean(), "baseline_solved_pct": 100 * b.solved.mean(),
                         "episodes_to_converge_median": metrics.median(c.episodes_to_converge),
                         "baseline_episodes_to_converge_median": metrics.median(b.episodes_to_converge),
                         "first100": c.first100.mean(), "baseline_first100": b.first100.mean()})
    table = pd.DataFrame(rows)
    table["p_bh"] = verdict.bh(table.p_value)  # every test of this table at once
    lines = [f"# {title}", "",
             f"Mountain car, 250 episodes; the baseline is {baseline} at the same seeds. Converged: our "
             "rule; Δ with a 95 % bootstrap CI and a two-sided permutation p, Benjamini-Hochberg-adjusted over "
             f"the table's {int(table.p_value.notna().sum())} tests; bold where the adjusted p < {verdict.SIGNIFICANT}. "
             "A Δ whose interval holds 0 cannot be told from noise. Episodes to converge over all seeds "
             f"({metrics.QUANTILE_RULE}; never: > 250).", "",
             "| switched | scheme | seeds | converged | Δ converged (95 % CI) | p | p (BH) | solved (gym) | "
             "episodes to converge, all seeds: median (baseline's) | first-100 return (baseline's) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for _, r in table.iterrows():
        med, bmed = (tables.episodes_text(v, 250) for v in (r.episodes_to_converge_median,
                                                             r.baseline_episodes_to_converge_median))
        ci = "" if np.isnan(r.d_ci_low) else f" ({r.d_ci_low:+.0f}, {r.d_ci_high:+.0f})"
        d = verdict.bold_if_significant(f"{r.d_converged_pct:+.0f}", r.p_bh)
        lines.append(f"| {r.switched} | {r.scheme} | {r.seeds} | {r.converged_pct:.0f} % | {d}{ci} "
                     f"| {r.p_value:.3f} | {r.p_bh:.3f} | {r.solved_pct:.0f} % | {med} ({bmed}) | {r.first100:.1f} ({r.baseline_first100:.1f}) |")
    return "\n".join(lines) + "\n", table


def ablation_on(out: Path) -> tuple[str, pd.DataFrame]:
    """Ablation (a): from paper_text, one switch on; baseline outputs/paper/mountain_car."""
    cells = {k: (f"paper_text+{k}", seeds) for k, (_, _, seeds) in SWITCHES.items()}
    return ablation(out, PAPER_TEXT, cells, "Ablation (a): from the paper's text, one difference of the authors' "
                    "code switched on (its notebook value)", "`setting=paper_text` (`outputs/paper/mountain_car`)")


def ablation_off(out: Path) -> tuple[str, pd.DataFrame]:
    """Ablation (b): from authors_code, one switch back to paper_text's value; baseline table1/."""
    cells = {k: (f"authors_code-{k}", OFF_SEEDS) for k in SWITCHES_OFF}
    return ablation(out, out / "table1", cells, "Ablation (b): from the authors' code, one difference switched "
                    "back (paper_text's value)", "`setting=authors_code` (`table1/`)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "outputs/authors_code/mountain_car")
    parser.add_argument("--tables-only", action="store_true")
    parser.add_argument("--check-resume", action="store_true")
    args = parser.parse_args()
    out = args.out.resolve()
    tic = time.time()
    if not args.tables_only:
        # Two jobs per sweep, one per core: the sweeper splits each cell (at most 80 runs, so one
        # or two batches of the default batch_size 40) over the parallel launcher's workers.
        sweep(out / "printout", [*AUTHORS, "scheme=back", PRINTOUT_SEEDS], args.check_resume)
        sweep(out / "table1", [*AUTHORS, SCHEMES, TABLE1_SEEDS], args.check_resume)
        for switch, (overrides, schemes, seeds) in SWITCHES.items():
            sweep(out / "ablation" / f"paper_text+{switch}", ["setting=paper_text", "env=mountain_car", *overrides,
                                                              f"scheme={schemes}", f"seed={seeds}"], args.check_resume)
        for switch, (overrides, schemes) in SWITCHES_OFF.items():
            sweep(out / "ablation" / f"authors_code-{switch}", [*AUTHORS, *overrides, f"scheme={schemes}",
                                                                f"seed={OFF_SEEDS}"], args.check_resume)
        if args.check_resume:
            return
    text, per = printout(out)
    (out / "printout.md").write_text(text)
    per.to_csv(out / "printout.csv", index=False)
    text, table = table1(out)
    (out / "table1.md").write_text(text)
    table.to_csv(out / "table1.csv", index=False)
    for name, make in [("ablation", ablation_on), ("ablation_off", ablation_off)]:
        text, table = make(out)
        (out / f"{name}.md").write_text(text)
        table.to_csv(out / f"{name}.csv", index=False)
    if not args.tables_only:
        subprocess.run([sys.executable, "scripts/write_manifest.py", str(out), "--wall-s", str(int(time.time() - tic)),
                        "--command", "python scripts/authors_code_mountain_car.py", "--pack", "ablation", "printout",
                        "table1"], check=True, cwd=ROOT)
    print(f"done in {time.time() - tic:.0f}s: {out}")


if __name__ == "__main__":
    main()
