"""The authors' notebook as a second anchor: the printout check, the one-at-a-time ablation between
``setting=paper_text`` and ``setting=authors_code``, and the gridworld figures under both.

    python scripts/authors_code.py                 # everything into outputs/authors_code/ (733 s, both cores)
    python scripts/authors_code.py --tables-only   # rebuild the tables and figures from the runs
    python scripts/authors_code.py --check-resume  # each committed sweep resumes as complete (on a copy)

Every run is an ordinary ``pba-bench -m`` sweep (resumable: rerunning trains only what is
missing). Then ``ablation.md``/``.csv`` (BH-adjusted p per delta), ``printout.md`` and
``printout_summary.csv`` (the printed mean against our interval, its verdict) and ``figures.png`` are written, and the
MANIFEST (curves kept for the printout runs and the two baseline cells; the others pruned).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import study  # noqa: E402  (beside this script)
from pba_bench import packed  # noqa: E402
from pba_bench.report import stats, tables, verdict  # noqa: E402
from pba_bench.report.collect import collect  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SCHEMES = "scheme=none,pbrs,ahead,back"
SEEDS = "seed=0-49"  # --seeds for a quick look
PRINTOUT_SEEDS = "seed=0-99"
P_JUMPS = "env.p_jump=0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0"
PAPER_POTENTIALS = ["scheme.state_potential=pba_bench.paper_potentials:puddle_jump_pbrs",
                    "scheme.action_potential=pba_bench.paper_potentials:puddle_jump_pba",
                    "scheme.terminal_potential=0.0"]
AUTHORS_POTENTIALS = ["scheme.state_potential=pba_bench.paper_potentials:puddle_jump_authors_pbrs",
                      "scheme.action_potential=pba_bench.paper_potentials:puddle_jump_authors_pba",
                      "scheme.terminal_potential=20.0"]
# Each difference between the paper's text and the notebook: (paper_text value, authors_code value).
SWITCHES = {
    "puddle": (["env.puddle=block"], ["env.puddle=restart"]),
    "alias_direction": (["env.aliased_cell=[8,9]"], ["env.aliased_cell=[9,8]"]),
    "goal_reward": (["env.goal_reward=999.95"], ["env.goal_reward=1000.0"]),
    "time_limit": (["env.max_episode_steps=500"], ["env.max_episode_steps=1001"]),
    "potentials": (PAPER_POTENTIALS, AUTHORS_POTENTIALS),
    "lookback_start": (["scheme.lookback_start=zero"], ["scheme.lookback_start=start_up"]),
    "learning_rates": (["algo.lr_actor=0.2", "algo.lr_critic=0.001"], ["algo.lr_actor=0.001", "algo.lr_critic=0.2"]),
    "actor_update": (["algo.actor_update=softmax"], ["algo.actor_update=taken_action"]),
}
# The two halves of the learning-rate switch, each alone: which of the two rates matters.
RATE_PARTS = {
    "lr_actor_only": (["algo.lr_actor=0.2"], ["algo.lr_actor=0.001"]),
    "lr_critic_only": (["algo.lr_critic=0.001"], ["algo.lr_critic=0.2"]),
}
SUBDIR = "hydra.sweep.subdir=${scheme.name}_seed${seed}"  # short names: a cell's overrides are its folder's


CHECK_RESUME = False  # --check-resume: resume each sweep on a copy and require "launching 0"


def sweep(out: Path, overrides: list[str], subdir: str | None = SUBDIR) -> None:
    """One of this study's sweeps (``study.sweep``; ``subdir=None``: Hydra's folder names, from the overrides)."""
    study.sweep(out, overrides, subdir, CHECK_RESUME)


def cell_name(setting: str, switched: list[str]) -> str:
    sign = "+" if setting == "paper_text" else "-"
    return setting + "".join(f"{sign}{s}" for s in switched)


def cell_overrides(setting: str, switched: list[str]) -> list[str]:
    side = 1 if setting == "paper_text" else 0  # paper_text switches to the authors' value, and back
    return [f"setting={setting}", *[o for s in switched for o in (SWITCHES | RATE_PARTS)[s][side]]]


def run_cell(out: Path, setting: str, switched: list[str], seeds: str) -> None:
    sweep(out / "ablation" / cell_name(setting, switched), [*cell_overrides(setting, switched), SCHEMES, seeds])


def cell_runs(out: Path) -> pd.DataFrame:
    frames = []
    for name in packed.subfolders(out / "ablation"):  # packed (committed) or folders (being run)
        d = out / "ablation" / name
        runs = collect([d]).runs
        setting = d.name.split("+")[0].split("-")[0]
        switched = d.name[len(setting):].lstrip("+-").replace("+", " & ").replace("-", " & ") or "—"
        frames.append(runs.assign(cell=d.name, start=setting, switched=switched))
    return pd.concat(frames, ignore_index=True)


def effects(runs: pd.DataFrame) -> pd.DataFrame:
    """Per start, switch and scheme: converged % and first-100 return minus the start's own cell."""
    rows = []
    for (start, scheme), g in runs.groupby(["start", "scheme.name"]):
        base = g[g.cell == start]
        for cell, c in g[g.cell != start].groupby("cell"):
            conv = stats.compare_means(c.converged.astype(float), base.converged.astype(float))
            ret = stats.compare_means(c.mean_return_first_100, base.mean_return_first_100)
            rows.append({"start": start, "switched": c.switched.iloc[0], "scheme": scheme,
                         "d_converged_pct": 100 * conv["diff"], "d_converged_ci_low": 100 * conv["ci_low"],
                         "d_converged_ci_high": 100 * conv["ci_high"], "d_converged_p": conv["p_value"],
                         "d_first100": ret["diff"], "d_first100_ci_low": ret["ci_low"],
                         "d_first100_ci_high": ret["ci_high"], "d_first100_p": ret["p_value"]})
    out = pd.DataFrame(rows)
    # every test of the table adjusted at once (Benjamini-Hochberg): a bold cell is a finding
    adjusted = verdict.bh(np.r_[out.d_converged_p.to_numpy(float), out.d_first100_p.to_numpy(float)])
    out["d_converged_p_bh"], out["d_first100_p_bh"] = adjusted[: len(out)], adjusted[len(out):]
    return out


def top_two(effect: pd.DataFrame) -> list[str]:
    """The two single switches from paper_text with the largest mean gain in converged % over the
    four schemes (ties: first-100 return)."""
    single = effect[(effect.start == "paper_text") & effect.switched.isin(list(SWITCHES))]
    score = single.groupby("switched")[["d_converged_pct", "d_first100"]].mean()
    return list(score.sort_values(["d_converged_pct", "d_first100"], ascending=False).index[:2])


def ablation_markdown(runs: pd.DataFrame, effect: pd.DataFrame) -> str:
    conv = tables.convergence_table(runs, ["start", "switched", "scheme.name"])
    order = {name: i for i, name in enumerate(["—", *SWITCHES, *RATE_PARTS])}  # baseline first, then in order
    conv = conv.assign(_s=conv.start != "paper_text", _w=conv.switched.map(lambda w: order.get(w, len(order))))
    conv = conv.sort_values(["_s", "_w", "switched", "scheme.name"]).drop(columns=["_s", "_w"])
    seeds, episodes = int(conv.runs.max()), int(conv.episodes.max())
    lines = ["# Ablation: the paper's text vs the authors' code, one difference at a time", "",
             f"Aliased gridworld, p_j = 0.2, {seeds} seeds x {episodes} episodes per scheme and cell. From `paper_text`",
             "each difference is switched to the authors' value; from `authors_code` each is switched back;",
             "`lr_actor_only` and `lr_critic_only` switch one half of `learning_rates` alone.",
             "Converged: the trailing-10 mean return stays >= 0.95 J* (J* of each cell's own env) to the end.",
             "Each Δ: 95 % bootstrap CI and two-sided permutation p, Benjamini-Hochberg-adjusted over all "
             f"{2 * len(effect)} tests of this table; bold where the adjusted p < {verdict.SIGNIFICANT}.",
             "", "| start | switched | scheme | converged (95 % Wilson CI) | Δ converged vs start (95 % CI; BH p) |"
             f" {tables.ETC_HEADER} | first-100 return (95 % CI) | Δ first-100 vs start (95 % CI; BH p) |",
             "|---|---|---|---|---|---|---|---|"]
    eff = effect.set_index(["start", "switched", "scheme"])
    for _, r in conv.iterrows():
        key = (r.start, r.switched, r["scheme.name"])
        if key in eff.index:
            e = eff.loc[key]
            d_conv = verdict.bold_if_significant(f"{e.d_converged_pct:+.0f}", e.d_converged_p_bh) + \
                f" ({e.d_converged_ci_low:+.0f}, {e.d_converged_ci_high:+.0f}; p = {e.d_converged_p_bh:.3g})"
            d_ret = verdict.bold_if_significant(f"{e.d_first100:+.1f}", e.d_first100_p_bh) + \
                f" ({e.d_first100_ci_low:+.1f}, {e.d_first100_ci_high:+.1f}; p = {e.d_first100_p_bh:.3g})"
        else:
            d_conv = d_ret = "—"
        med = " ".join([tables.episodes_text(r.episodes_to_converge_median, r.episodes), "[" + ", ".join(
            tables.episodes_text(r[f"episodes_to_converge_{q}"], r.episodes) for q in ("q25", "q75")) + "]"])
        lines.append(f"| {r.start} | {r.switched} | {r['scheme.name']} | {r.converged_pct:.0f} % "
                     f"({r.converged_ci_low_pct:.0f}–{r.converged_ci_high_pct:.0f} %) | {d_conv} | {med} | "
                     f"{r.mean_return_first_100:.1f} ({r.mean_return_first_100_ci_low:.1f}, "
                     f"{r.mean_return_first_100_ci_high:.1f}) | {d_ret} |")
    summary = effect.groupby(["start", "switched"])[["d_converged_pct", "d_first100"]].mean().reset_index()
    lines += ["", "## Mean effect over the four schemes", "",
              "| start | switched | mean Δ converged (points) | mean Δ first-100 return |", "|---|---|---|---|"]
    for _, r in summary.sort_values(["start", "d_converged_pct"], ascending=[False, False]).iterrows():
        lines.append(f"| {r.start} | {r.switched} | {r.d_converged_pct:+.1f} | {r.d_first100:+.1f} |")
    return "\n".join(lines) + "\n"


PRINTED_MEAN = 973.894125  # the notebook's printed mean reward (look-back, 10 runs x 200 episodes)


def printout_markdown(out: Path) -> str:
    col = collect([out / "printout"])
    runs = col.runs.sort_values("seed")
    means = np.array([col.curves[r]["env_return"].to_numpy(float).mean() for r in runs.run])
    tens = means[: len(means) // 10 * 10].reshape(-1, 10).mean(axis=1)  # seeds 0-9, 10-19, ...
    seeds = f"{runs.seed.min()}-{runs.seed.max()}"
    low, high = stats.bootstrap_mean_ci(means)
    margin = verdict.RETURN_MARGIN_SHARE * abs(PRINTED_MEAN)
    said = verdict.verdict(PRINTED_MEAN, low, high, margin)
    pd.DataFrame([{"measure": "mean reward, all episodes", "printed": PRINTED_MEAN, "ours": means.mean(),
                   "ci_low": low, "ci_high": high, "runs": len(means), "ten_run_min": tens.min(),
                   "ten_run_max": tens.max(), "margin": margin, "verdict": said}]).to_csv(
        out / "printout_summary.csv", index=False)
    return "\n".join([
        "# The authors' printout, rerun",
        "",
        f"`setting=authors_code scheme=back episodes=200`, p_j = 0.2, seeds {seeds}: the notebook's experiment",
        "cell (10 unseeded runs x 200 episodes, look-back) printed a mean reward over all episodes and runs",
        "of 973.894125.",
        "",
        f"- mean over all {len(means)} runs x 200 episodes: **{means.mean():.2f}** (95 % bootstrap CI over runs "
        f"{low:.2f}–{high:.2f})",
        f"- verdict (`pba_bench.report.verdict`: the printed value inside our 95 % interval, which is at most "
        f"{margin:.1f} wide = 10 % of it): **{said}**",
        f"- the {len(tens)} means of 10 runs each (seeds 0-9, 10-19, ...): min {tens.min():.2f}, "
        f"median {np.median(tens):.2f}, max {tens.max():.2f}, standard deviation {tens.std(ddof=1):.2f}",
        f"- 10-run means: {', '.join(f'{t:.2f}' for t in tens)}",
        "",
    ])


def figure(out: Path, paper_pjump: Path) -> None:
    """Curves at p_j = 0.2 and first-100 return vs p_j, paper_text beside authors_code."""
    fig, axes = plt.subplots(2, 2, figsize=(13, 9))
    for row, (label, cell, pjump) in enumerate([("paper_text", "paper_text", paper_pjump),
                                                ("authors_code", "authors_code", out / "pjump_authors_code")]):
        with packed.readable(out / "ablation") as cells:  # packed (committed) or folders (being run)
            bands = pd.read_csv(Path(cells) / cell / "curves.csv")
        ax = axes[row, 0]
        for group, b in bands.groupby("group", sort=False):
            line, = ax.plot(b.episode, b.mean_env_return, label=group, lw=1.2)
            ax.fill_between(b.episode, b.ci_low, b.ci_high, color=line.get_color(), alpha=0.2, lw=0)
        ax.set(title=f"setting={label}: p_j = 0.2, 50 seeds", xlabel="episode", ylabel="mean env return (95 % band)")
        points = pd.read_csv(pjump / "p_jump.csv")
        ax = axes[row, 1]
        for group, g in points.groupby("group", sort=False):
            yerr = np.vstack([g.mean_return_first_100 - g.ci_low, g.ci_high - g.mean_return_first_100])
            ax.errorbar(g.p_jump, g.mean_return_first_100, yerr=np.nan_to_num(yerr), marker="o", capsize=3, label=group)
        ax.set(title=f"setting={label}: first-100 return vs p_j, 50 seeds", xlabel="p_j",
               ylabel="mean return, first 100 episodes (95 % CI)")
        for ax in axes[row]:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "figures.png", dpi=100)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "outputs/authors_code")
    parser.add_argument("--paper-pjump", type=Path, default=ROOT / "outputs/paper/gridworld_pjump",
                        help="today's p_j sweep (setting=paper_text), for the figure")
    parser.add_argument("--tables-only", action="store_true")
    parser.add_argument("--seeds", default=SEEDS.split("=")[1], help="seeds per scheme and cell (default 0-49)")
    parser.add_argument("--printout-seeds", default=PRINTOUT_SEEDS.split("=")[1])
    parser.add_argument("--check-resume", action="store_true")
    args = parser.parse_args()
    global CHECK_RESUME
    CHECK_RESUME = args.check_resume
    seeds = f"seed={args.seeds}"
    out = args.out.resolve()
    tic = time.time()
    if not args.tables_only:
        sweep(out / "printout", ["setting=authors_code", "scheme=back", "episodes=200", f"seed={args.printout_seeds}"])
        for setting in ("paper_text", "authors_code"):
            run_cell(out, setting, [], seeds)
            for switch in [*SWITCHES, *RATE_PARTS]:
                run_cell(out, setting, [switch], seeds)
    runs = cell_runs(out)
    effect = effects(runs)
    first, second = top_two(effect)
    if not args.tables_only:  # the 2x2 of the top two switches, in both directions
        for setting in ("paper_text", "authors_code"):
            run_cell(out, setting, [first, second], seeds)
        sweep(out / "pjump_authors_code", ["setting=authors_code", P_JUMPS, SCHEMES, seeds], subdir=None)
        if args.check_resume:  # every sweep resumed as complete: nothing new to tabulate
            return
        runs = cell_runs(out)
        effect = effects(runs)
    (out / "ablation.md").write_text(ablation_markdown(runs, effect))
    conv = tables.convergence_table(runs, ["start", "switched", "scheme.name"])
    conv.merge(effect.rename(columns={"scheme": "scheme.name"}), how="left").to_csv(out / "ablation.csv", index=False)
    (out / "printout.md").write_text(printout_markdown(out))
    figure(out, args.paper_pjump)
    print(f"top two switches from paper_text: {first}, {second}")
    if not args.tables_only:
        keep = ["printout", "ablation/paper_text", "ablation/authors_code"]
        subprocess.run([sys.executable, "scripts/write_manifest.py", str(out), "--wall-s", str(int(time.time() - tic)),
                        "--command", "python scripts/authors_code.py", "--keep-curves", *keep,
                        "--pack", "ablation", "pjump_authors_code", "printout"], check=True, cwd=ROOT)
    print(f"done in {time.time() - tic:.0f}s: {out}")


if __name__ == "__main__":
    main()
