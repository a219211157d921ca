"""Render the README's and the docs' claims from the committed result files, and check them.

    python scripts/claims.py          # fill every <!-- claims:NAME --> ... <!-- /claims:NAME --> block
    python scripts/claims.py --check  # exit 1 if a block differs from its rendering, is missing, or a
                                      # source file is missing (every number in a block has a source)

Every number in a block is read from a committed report file (named beside each renderer) and every
verdict is computed by ``pba_bench.report.verdict``: a reported value outside our 95 % interval:
disagree; inside an interval at most the stated margin wide: agree; inside a wider one: inconclusive.
Claims of a direction ("X beats Y", "shortens") are said only where their interval or adjusted test
supports them. ``--docs DIR`` reads and writes the markdown under DIR instead of the repository
(the sources stay the repository's): how tests/test_claims.py tampers with a copy.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as sps

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from pba_bench import metrics  # noqa: E402
from pba_bench.report import stats, verdict  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
V = verdict
PAPER_TABLE1 = {"none": 10, "pbrs": 20, "ahead": 40, "back": 100}  # % of 10 runs, the paper's Table 1
SCHEME = {"none": "no advice", "pbrs": "PBRS", "ahead": "look-ahead PBA", "back": "look-back PBA"}
EXACT_RELATIVE = 1e-6  # an exact check's gap at most this share of its scale (1 where none): rounding


class NoSource(Exception):
    """A number's source file is missing."""


def src(rel: str) -> Path:
    path = ROOT / rel
    if not path.is_file():
        raise NoSource(f"{rel}: source missing")
    return path


def csv(rel: str) -> pd.DataFrame:
    return pd.read_csv(src(rel))


def js(rel: str) -> dict:
    return json.loads(src(rel).read_text())


def manifest_seconds(rel: str) -> int:
    """``wall_time_s`` of a committed MANIFEST."""
    for line in src(rel).read_text().splitlines():
        if line.startswith("wall_time_s:"):
            return int(line.split(":", 1)[1])
    raise NoSource(f"{rel}: no wall_time_s")


def pct(x: float) -> str:
    return f"{x:.0f} %"


def share(r, low="converged_ci_low_pct", high="converged_ci_high_pct", value="converged_pct") -> str:
    return f"{r[value]:.0f} % ({r[low]:.0f}–{r[high]:.0f} %)"


def bold(v: str) -> str:
    return f"**{v}**" if v == V.DISAGREE else v


def episodes(x: float, budget: int) -> str:
    return f"> {budget}" if not np.isfinite(x) else f"{x:g}"


def exact_verdict(gap: float, scale: float | None) -> str:
    return V.AGREE if gap <= EXACT_RELATIVE * (scale or 1.0) else V.DISAGREE


def sci(x: float) -> str:
    if abs(x) >= 0.01:
        return f"{x:.2g}"
    text = f"{x:.1e}".replace("e-0", "e-").replace("e+00", "")
    return "1" + text[3:] if text.startswith("1.0e") else text


# --- the paper's claims --------------------------------------------------------------------------

def table1_rows() -> list[str]:
    """Table 1: outputs/paper/mountain_car (30 seeds), outputs/authors_code/mountain_car/table1.csv."""
    ours = csv("outputs/paper/mountain_car/convergence_table.csv").set_index("scheme.name")
    auth = csv("outputs/authors_code/mountain_car/table1.csv")
    auth = auth[auth.setting == "authors_code"].set_index("scheme")
    rows = []
    for i, s in enumerate(("none", "pbrs", "ahead", "back")):
        o, a, paper = ours.loc[s], auth.loc[s], PAPER_TABLE1[s]
        vo = V.verdict(paper, o.converged_ci_low_pct, o.converged_ci_high_pct, V.SHARE_MARGIN_POINTS)
        va = V.verdict(paper, a.converged_ci_low, a.converged_ci_high, V.SHARE_MARGIN_POINTS)
        measured = f"{share(o)} of {o.runs} seeds"
        auth_share = f"{a.converged_pct:.0f} % ({a.converged_ci_low:.0f}–{a.converged_ci_high:.0f} %)"
        if s == "back":
            measured += (f", median {episodes(o.episodes_to_converge_median, o.episodes)} episodes over all seeds; "
                         f"`authors_code`: {auth_share}, median {episodes(a.episodes_to_converge_median, 250)} "
                         f"[{episodes(a.episodes_to_converge_q25, 250)}, {episodes(a.episodes_to_converge_q75, 250)}]"
                         " over all 10")
        elif i == 0:
            measured += f"; with the authors' code's settings (`authors_code`, {a.runs} seeds): {auth_share}"
        else:
            measured += f"; `authors_code`: {auth_share}"
        claim = ("Mountain car, Table 1: seeds converging to the goal, no advice" if i == 0 else f"… {SCHEME[s]}")
        rows.append(f"| {claim} | {paper} % | {measured} | {bold(vo)}; `authors_code`: {bold(va)} |")
    return rows


def mc_printout_row() -> str:
    """outputs/authors_code/mountain_car/printout_summary.csv."""
    t = csv("outputs/authors_code/mountain_car/printout_summary.csv").set_index("measure")
    g, last, first = t.loc["goal_share_pct"], t.loc["last_return"], t.loc["first100"]
    return (f"| The authors' mountain-car notebook prints 10 look-back runs: the goal in {g.printed:.1f} % of episodes, "
            f"first-100 return {first.printed:.1f}, last-episode return {last.printed:.1f} | printout | `authors_code`, "
            f"50 seeds: the goal in {g.ours:.1f} %, first-100 {first.ours:.1f} ({first.ci_low:.1f}–{first.ci_high:.1f}; "
            f"{first.verdict}), last episode {last.ours:.1f} ({last.ci_low:.1f}–{last.ci_high:.1f}): "
            f"{last.printed:.1f} lies {'outside' if last.verdict == V.DISAGREE else 'inside'} | {bold(g.verdict)} |")


def gridworld_speed_row() -> str:
    """outputs/paper/gridworld_p0.2 (aliased, paper_text) and outputs/authors_code/pjump_authors_code
    (p_j = 0.2): the paper's ~5x (25 vs 125 episodes) against the ratio of all-seed medians."""
    text = csv("outputs/paper/gridworld_p0.2/convergence_table.csv")
    text = text[text["env.alias"]]
    runs = csv("outputs/authors_code/pjump_authors_code/runs.csv")
    runs = runs[np.isclose(runs["env.p_jump"], 0.2)]
    back, none = (metrics.censored(runs[runs["scheme.name"] == s].episodes_to_converge.to_numpy(object))
                  for s in ("back", "none"))
    med_b, med_n = metrics.median(back), metrics.median(none)

    def ratio(b, n, axis=-1):
        return (np.percentile(n, 50, axis=axis, method="averaged_inverted_cdf")
                / np.percentile(b, 50, axis=axis, method="averaged_inverted_cdf"))

    ci = sps.bootstrap((back, none), ratio, vectorized=True, n_resamples=stats.N_RESAMPLES, method="percentile",
                       confidence_level=stats.CONFIDENCE, rng=np.random.default_rng(stats.SEED)).confidence_interval
    v_auth = V.verdict(5.0, ci.low, ci.high, V.RETURN_MARGIN_SHARE * 5.0)
    # as written: the paper's look-back converges (every seed, by its figure); ours hardly ever
    b = text.set_index("scheme.name").loc["back"]
    v_text = V.verdict(100.0, b.converged_ci_low_pct, b.converged_ci_high_pct, V.SHARE_MARGIN_POINTS)
    return (f"| Gridworld p_j = 0.2: look-back converges ~5× faster than no advice (25 vs 125 episodes) | figure | "
            f"as the text specifies (`setting=paper_text`): no scheme converges (≤ {text.converged_pct.max():.0f} % of "
            f"{text.runs.max()} seeds; look-back {share(b)}); with the authors' code's settings "
            f"(`setting=authors_code`): look-back at a median of {med_b:g} episodes, none at {med_n:g}, "
            f"{med_n / med_b:.1f}× ({ci.low:.1f}–{ci.high:.1f}) | {bold(v_text)} as written; "
            f"`authors_code`: faster, but {bold(v_auth)} on 5× |")


def pjump_row() -> str:
    """outputs/authors_code/pjump_authors_code and outputs/paper/gridworld_pjump convergence tables:
    look-back's first-100 interval wholly above every other scheme's, per p_j."""
    parts, verdicts = [], []
    for label, rel in (("`authors_code`", "outputs/authors_code/pjump_authors_code/convergence_table.csv"),
                       ("`paper_text`", "outputs/paper/gridworld_pjump/convergence_table.csv")):
        t = csv(rel)
        best = 0
        for pj, g in t.groupby("env.p_jump"):
            g = g.set_index("scheme.name")
            others = g.drop(index="back")
            best += bool((g.loc["back", "mean_return_first_100_ci_low"] > others.mean_return_first_100_ci_high).all())
        n = t["env.p_jump"].nunique()
        verdicts.append(V.AGREE if best == n else V.INCONCLUSIVE if best else V.DISAGREE)
        at = t[np.isclose(t["env.p_jump"], 0.1)].set_index("scheme.name").mean_return_first_100
        parts.append(f"{label}: look-back's interval above every other scheme's at {best} of {n} p_j "
                     f"(p_j = 0.1: {at['back']:.0f} vs none's {at['none']:.0f})")
    return (f"| Gridworld: look-back gives the highest first-100 return at small p_j | figure | {'; '.join(parts)} "
            f"| `authors_code`: {bold(verdicts[0])}; `paper_text`: {bold(verdicts[1])} |")


def gw_printout_row() -> str:
    """outputs/authors_code/printout_summary.csv."""
    r = csv("outputs/authors_code/printout_summary.csv").iloc[0]
    return (f"| The authors' notebook prints a mean reward of {r.printed:.2f} (look-back, 10 runs × 200 episodes) | "
            f"printout | {r.ours:.2f} ({r.ci_low:.2f}–{r.ci_high:.2f}) over {r.runs} seeds; its ten 10-run means span "
            f"{r.ten_run_min:.2f}–{r.ten_run_max:.2f} | {bold(r.verdict)} |")


def theory_rows() -> list[str]:
    """outputs/paper/exact_p0.2, outputs/theory/*.json, outputs/paper/soft_q_equivalence*/."""
    ex = js("outputs/paper/exact_p0.2/summary.json")
    v_stoch = V.DISAGREE if ex["deterministic"] and ex["certified_optimal"] else V.INCONCLUSIVE
    g = {name: js(f"outputs/theory/{name}.json") for name in
         ("prop1_pbrs_shift", "prop3_lookback_add_back", "thm1_lookahead", "thm1_lookahead_no_add_back", "thm1_lookback")}
    sq = js("outputs/paper/soft_q_equivalence/summary.json")
    sq1 = js("outputs/paper/soft_q_equivalence_terminal1/summary.json")
    checks = [(g["prop1_pbrs_shift"]["gap"], None), (sq["max_abs_delta_q_gap"], None),
              (g["prop3_lookback_add_back"]["gap"], g["prop3_lookback_add_back"]["scale"]),
              (g["thm1_lookahead"]["gap"], g["thm1_lookahead"]["scale"])]
    v_props = V.combined(exact_verdict(*c) for c in checks) if sq["actions_agree"] else V.DISAGREE
    back = g["thm1_lookback"]
    wie = {}
    for path in sorted((ROOT / "outputs/theory").glob("wiewiora_*/summary.json")):
        wie[path.parent.name] = json.loads(path.read_text())
    if len(wie) < 4:
        raise NoSource("outputs/theory/wiewiora_*/summary.json: fewer than 4 (learner x exploration)")
    pairs = [p for s in wie.values() for k, p in s.items() if isinstance(p, dict) and "actions_agree" in p]
    w_gap = max(p["max_abs_delta_q_gap"] for p in pairs)
    v_wie = V.AGREE if all(p["actions_agree"] for p in pairs) and w_gap <= EXACT_RELATIVE * 1000 else V.DISAGREE
    return [
        f"| The aliased states make every optimal policy stochastic | stated | a deterministic memoryless policy "
        f"attains the fully observed optimum J* = {ex['j_star_mdp']:.2f} (`outputs/paper/exact_p0.2`) | {bold(v_stoch)} |",
        f"| Prop. 1 (PBRS keeps the optimum), Prop. 2 (soft-Q + PBRS ≡ soft-Q from Q₀ + φ), Prop. 3 (look-back "
        f"needs no add-back), Thm. 1 for look-ahead | proved | measured gaps on the known model "
        f"(`outputs/theory/`): {sci(checks[0][0])}, {sci(checks[1][0])} (needs φ(terminal) = 0: with 1 it is "
        f"{sq1['max_abs_delta_q_gap']:.3f}), {sci(checks[2][0])}, {sci(checks[3][0] / checks[3][1])} relative "
        f"(finite differences; without the add-back {100 * g['thm1_lookahead_no_add_back']['relative_gap']:.0f} %) "
        f"| {bold(v_props)} |",
        f"| Look-back AC-PBA follows ∇J_M (\"the proof follows similarly\") | Thm. 1 | off by {back['gap']:.2f} "
        f"against max \\|∇J\\| = {back['scale']:.2f} in the episodic gridworld (derived and tested) | "
        f"{bold(exact_verdict(back['gap'], back['scale']))} |",
        f"| Wiewiora 2003: Q-learning/SARSA with PBRS ≡ from Q₀ + Φ(s); look-ahead advice acting on Q + φ ≡ from "
        f"Q₀ + φ(s,a) | proved | same actions under the same random numbers, \\|ΔQ − ΔQ′\\| ≤ {sci(w_gap)} "
        f"(Q ≈ 1,000) for {', '.join(sorted(k.removeprefix('wiewiora_') for k in wie))} "
        f"(`outputs/theory/wiewiora_*`) | {bold(v_wie)} |",
    ]


def advice_rows() -> list[str]:
    """outputs/advice/table.csv: "fails" = the optimal share's interval wholly below 95 %."""
    t = csv("outputs/advice/table.csv")

    def row(task, advice, learner):
        return t[(t["env.id"] == task) & (t.advice == advice) & (t.learner == learner)].iloc[0]

    toy, grid = "pba_bench/AdviceToy-v0", "pba_bench/AdviceGrid-v0"
    d_toy, d_grid = row(toy, "bad", "DPBA uncorrected"), row(grid, "bad", "DPBA uncorrected")
    p_toy, p_grid = row(toy, "bad", "PIES"), row(grid, "bad", "PIES")
    fails = [r.optimal_ci_high_pct < 95 for r in (d_toy, d_grid)]
    holds = [r.optimal_ci_low_pct >= 95 for r in (p_toy, p_grid)]
    v_d = V.AGREE if all(fails) else V.DISAGREE if not any(fails) else V.INCONCLUSIVE
    v_p = V.AGREE if all(holds) else V.INCONCLUSIVE
    return [
        f"| Behboudian et al. 2020: DPBA fails with bad advice (2×2 toy; 20×20 grid) | figures | uncorrected DPBA's "
        f"final greedy start action optimal in {d_toy.start_optimal_pct:.0f} % ({d_toy.optimal_ci_low_pct:.0f}–"
        f"{d_toy.optimal_ci_high_pct:.0f} %) of {d_toy.runs} toy runs, {d_toy.steps_last_10:.0f} steps per episode at "
        f"the end; {d_grid.start_optimal_pct:.0f} % ({d_grid.optimal_ci_low_pct:.0f}–{d_grid.optimal_ci_high_pct:.0f} %) "
        f"on the grid, {d_grid.steps_last_10:,.0f} steps per episode (`bash scripts/advice.sh`; fails: below 95 %) "
        f"| {bold(v_d)} |",
        f"| … PIES does not | figures | {p_toy.start_optimal_pct:.0f} % ({p_toy.optimal_ci_low_pct:.0f}–"
        f"{p_toy.optimal_ci_high_pct:.0f} %) optimal on the toy, {p_grid.start_optimal_pct:.0f} % "
        f"({p_grid.optimal_ci_low_pct:.0f}–{p_grid.optimal_ci_high_pct:.0f} %) on the grid | {bold(v_p)} |",
    ]


def render_paper() -> str:
    head = ["| claim (paper) | paper | measured here | verdict |", "|---|---|---|---|"]
    return "\n".join([*head, *table1_rows(), mc_printout_row(), gridworld_speed_row(), pjump_row(), gw_printout_row(),
                      *theory_rows(), *advice_rows()])


RULE = (f"Verdicts by one rule (`pba_bench/report/verdict.py`): the paper's value outside our 95 % interval: "
        f"disagree; inside one at most {V.SHARE_MARGIN_POINTS:g} points (shares) or "
        f"{100 * V.RETURN_MARGIN_SHARE:.0f} % of the value (returns, ratios) wide: agree; inside a wider one: "
        f"inconclusive; exact checks agree when the measured gap is at most {sci(EXACT_RELATIVE)} of its scale.")


def render_rule() -> str:
    return RULE


# --- the suite ------------------------------------------------------------------------------------

TASKS = [("CartPole-v1", "CartPole-v1"), ("Acrobot-v1", "Acrobot-v1"), ("MountainCar-v0", "MountainCar-v0"),
         ("MountainCarContinuous-v0", "the paper's mountain car")]


def _steps(x: float) -> str:
    return "not reached" if not np.isfinite(x) else f"{x:,.0f}"


def render_suite() -> str:
    """outputs/suite/table.csv, the tuned rows (algo.preset=zoo)."""
    t = csv("outputs/suite/table.csv")
    lines = ["| task | tuned | median env steps to threshold, all runs: none / PBRS / look-back | converged "
             "(of 5 each) | final eval: none / PBRS / look-back |", "|---|---|---|---|---|"]
    for env, label in TASKS:
        for i, algo in enumerate(("sb3_ppo (zoo)", "sb3_a2c (zoo)")):
            g = t[(t.env == env) & (t.algo == algo)].set_index("scheme").loc[["none", "pbrs", "back"]]
            steps = " / ".join(_steps(x) for x in g.env_steps_to_threshold_median)
            conv = ", ".join(f"{round(p * r / 100):.0f}" for p, r in zip(g.converged_pct, g.runs))
            final = " / ".join(f"{x:.4g}" for x in g.final_eval_return)
            lines.append(f"| {label if i == 0 else ''} | {algo.split()[0].removeprefix('sb3_').upper()} | {steps} "
                         f"| {conv} | {final} |")
    return "\n".join(lines)


def _agg(t: pd.DataFrame, learner: str, scheme: str):
    return t[(t.learner == learner) & (t.scheme == scheme)].iloc[0]


def _iqm(r) -> str:
    return f"{r.iqm:.2f} ({r.iqm_ci_low:.2f}–{r.iqm_ci_high:.2f})"


def _p(r) -> str:
    return f"P = {r.p_improvement_over_none:.2f} ({r.p_improvement_ci_low:.2f}–{r.p_improvement_ci_high:.2f})"


def _helps(r) -> str:
    """P(scheme > none)'s interval: above 1/2 helps, below hurts, else not shown."""
    if r.p_improvement_ci_low > 0.5:
        return "helps"
    return "hurts" if r.p_improvement_ci_high < 0.5 else "not shown"


def render_suite_findings() -> str:
    """outputs/suite/aggregate.csv, outputs/suite/table.csv, outputs/zoo_check/table.csv."""
    a = csv("outputs/suite/aggregate.csv")
    t = csv("outputs/suite/table.csv")
    ppo_n, ppo_b = _agg(a, "sb3_ppo (zoo)", "none"), _agg(a, "sb3_ppo (zoo)", "back")
    a2c = [_agg(a, "sb3_a2c (zoo)", s) for s in ("none", "pbrs", "back")]
    tasks = ", ".join(ppo_n.tasks.split())
    untuned = []
    for learner in ("ac_nn", "sb3_a2c", "sb3_ppo"):
        none = _agg(a, learner, "none")
        rest = a[(a.learner == learner) & (a.scheme != "none")]
        best = rest.loc[rest.iqm.idxmax()]
        untuned.append(f"`{learner}` {none.iqm:.2f} → {best.iqm:.2f} with {SCHEME.get(best.scheme, best.scheme)} "
                       f"({_p(best)}: {_helps(best)})")
    cart = t[t.env == "CartPole-v1"]
    shorter = []
    for algo in ("sb3_ppo (zoo)", "sb3_a2c (zoo)"):
        g = cart[cart.algo == algo].set_index("scheme")
        n, p = g.loc["none"], g.loc["pbrs"]
        shown = p.env_steps_to_threshold_ci_high < n.env_steps_to_threshold_ci_low
        shorter.append(f"{algo.split()[0].removeprefix('sb3_').upper()} {p.env_steps_to_threshold_median:,.0f} "
                       f"({p.env_steps_to_threshold_ci_low:,.0f}–{p.env_steps_to_threshold_ci_high:,.0f}) against "
                       f"{n.env_steps_to_threshold_median:,.0f} ({n.env_steps_to_threshold_ci_low:,.0f}–"
                       f"{n.env_steps_to_threshold_ci_high:,.0f}): {'shorter' if shown else 'the intervals overlap, not shown'}")
    z = csv("outputs/zoo_check/table.csv")
    zv = []
    for _, r in z.iterrows():
        x = np.array([float(v) for v in str(r.per_seed).split()])
        lo, hi = stats.bootstrap_mean_ci(x)
        zv.append(V.verdict(r.zoo_mean, lo, hi, V.RETURN_MARGIN_SHARE * abs(r.zoo_mean)))
    counts = {k: zv.count(k) for k in (V.AGREE, V.DISAGREE, V.INCONCLUSIVE)}
    misses = ", ".join(f"{r.algo.upper()} {r.env_id}" for (_, r), v in zip(z.iterrows(), zv) if v == V.DISAGREE)
    return "\n".join([
        f"- **Tuned, the learners leave shaping little to add.** Across the four tasks ({tasks}; interquartile "
        f"mean of final scores normalised random → threshold, Agarwal et al. 2021; `outputs/suite/aggregate.md`), "
        f"tuned PPO scores {_iqm(ppo_n)} without shaping, {_iqm(ppo_b)} with look-back, {_p(ppo_b)}: "
        f"{_helps(ppo_b)}; tuned A2C {a2c[0].iqm:.2f} / {a2c[1].iqm:.2f} / {a2c[2].iqm:.2f} (none / PBRS / "
        f"look-back). PBRS on CartPole, median env steps to the threshold: {'; '.join(shorter)}.",
        f"- **Untuned** (best scheme per learner, IQM none → best): {'; '.join(untuned)}.",
        f"- **The Zoo check** (`scripts/zoo_check.sh`, no shaping; the Zoo's published score against our 95 % "
        f"bootstrap interval of the seed mean, margin {100 * V.RETURN_MARGIN_SHARE:.0f} % of the score): "
        f"{counts[V.AGREE]} agree, {counts[V.DISAGREE]} disagree ({misses}), {counts[V.INCONCLUSIVE]} inconclusive "
        f"of {len(zv)} task × learner pairs ([why](docs/suite.md#check-against-the-zoos-table)).",
    ])


def render_timing_suite() -> str:
    """outputs/suite/MANIFEST."""
    return f"{manifest_seconds('outputs/suite/MANIFEST'):,} s"


def render_timing_paper() -> str:
    """outputs/paper/MANIFEST."""
    return f"{manifest_seconds('outputs/paper/MANIFEST'):,} s"


# --- the authors' code: why ----------------------------------------------------------------------

def _bh_text(p_raw: float, p_bh: float, tests: int) -> str:
    return f"p = {p_raw:.2g}, {p_bh:.2g} after BH over {tests} tests"


def render_gridworld_why() -> str:
    """outputs/authors_code/ablation.csv: the rates' and the potentials' effects from paper_text."""
    a = csv("outputs/authors_code/ablation.csv")
    tests = int(a.d_converged_p.notna().sum() + a.d_first100_p.notna().sum())
    cell = a[(a.start == "paper_text")].set_index(["switched", "scheme.name"])
    rates = cell.loc["learning_rates"]
    pot = cell.loc[("potentials", "back")]
    base = cell.loc[("—", "back")]
    others = [cell.loc[("potentials", s)].d_converged_p_bh for s in ("none", "pbrs", "ahead")]
    before = ", ".join(f"{cell.loc[('—', s)].converged_pct:.0f}" for s in ("none", "pbrs", "ahead", "back"))
    after = ", ".join(f"{rates.loc[s].converged_pct:.0f}" for s in ("none", "pbrs", "ahead", "back"))
    return (f"The rates decide whether anything converges: switched alone they lift none, PBRS, look-ahead and "
            f"look-back from {before} to {after} % converged (BH-adjusted p ≤ {rates.d_converged_p_bh.max():.2g}). "
            f"For look-back the potentials decide too: the notebook's alone lift it from {base.converged_pct:.0f} % "
            f"to {pot.converged_pct:.0f} % (Δ {pot.d_converged_pct:+.0f}, {pot.d_converged_ci_low:+.0f} to "
            f"{pot.d_converged_ci_high:+.0f}; {_bh_text(pot.d_converged_p, pot.d_converged_p_bh, tests)}"
            f"{'' if pot.d_converged_p_bh < V.SIGNIFICANT else ': not shown'}); the other schemes' convergence they "
            f"leave unmoved (adjusted p ≥ {min(others):.2g}).")


def render_mc_why() -> str:
    """outputs/authors_code/mountain_car/ablation.csv and ablation_off.csv: the init's effects."""
    on = csv("outputs/authors_code/mountain_car/ablation.csv").set_index(["switched", "scheme"])
    off = csv("outputs/authors_code/mountain_car/ablation_off.csv").set_index(["switched", "scheme"])
    ahead, pbrs, none_off = on.loc[("init", "ahead")], on.loc[("init", "pbrs")], off.loc[("init", "none")]
    n_on, n_off = int(on.p_value.notna().sum()), int(off.p_value.notna().sum())

    def said(r):
        return "shown" if r.p_bh < V.SIGNIFICANT else "suggestive, not shown"

    return (f"**Mountain car's look-ahead row and the notebook's init** (Glorot, zero biases): switched on alone in "
            f"`paper_text` it lifts look-ahead from {ahead.baseline_converged_pct:.0f} % to {ahead.converged_pct:.0f} % "
            f"({_bh_text(ahead.p_value, ahead.p_bh, n_on)}: {said(ahead)}) and PBRS to {pbrs.converged_pct:.0f} % "
            f"({pbrs.p_bh:.2g} adjusted); switched off in `authors_code` the no-advice runs fall from "
            f"{none_off.baseline_converged_pct:.0f} % to {none_off.converged_pct:.0f} % "
            f"({_bh_text(none_off.p_value, none_off.p_bh, n_off)}: {said(none_off)}). With 10–20 seeds per cell "
            f"no single switch is shown to make the row ([the ablations](docs/results.md#the-authors-mountain-car-code)).")


def render_mc_table1() -> str:
    """outputs/authors_code/mountain_car/table1.csv (both settings)."""
    t = csv("outputs/authors_code/mountain_car/table1.csv").set_index(["setting", "scheme"])
    lines = ["| scheme | paper | `paper_text` converged (30 seeds) | verdict | `authors_code` converged (10 seeds) | "
             "verdict | `authors_code` solved (gym) | `authors_code` episodes to converge, all seeds: median [IQR] |",
             "|---|---|---|---|---|---|---|---|"]
    for s in ("none", "pbrs", "ahead", "back"):
        p, a = t.loc[("paper_text", s)], t.loc[("authors_code", s)]
        lines.append(f"| {SCHEME[s]} | {PAPER_TABLE1[s]} % | {p.converged_pct:.0f} % ({p.converged_ci_low:.0f}–"
                     f"{p.converged_ci_high:.0f}) | {bold(p.verdict)} | {a.converged_pct:.0f} % ({a.converged_ci_low:.0f}–"
                     f"{a.converged_ci_high:.0f}) | {bold(a.verdict)} | {a.solved_pct:.0f} % ({a.solved_ci_low:.0f}–"
                     f"{a.solved_ci_high:.0f}) | {episodes(a.episodes_to_converge_median, 250)} "
                     f"[{episodes(a.episodes_to_converge_q25, 250)}, {episodes(a.episodes_to_converge_q75, 250)}] |")
    return "\n".join(lines)


def _ablation_table(rel: str, first: str) -> str:
    t = csv(rel)
    schemes = [s for s in ("none", "pbrs", "ahead", "back") if s in set(t.scheme)]
    lines = [f"| switched ({first}) | " + " | ".join(SCHEME[s] for s in schemes) + " |",
             "|---|" + "---|" * len(schemes)]
    for switch, g in t.groupby("switched", sort=False):
        g = g.set_index("scheme")
        cells = []
        for s in schemes:
            if s not in g.index:
                cells.append("—")
                continue
            r = g.loc[s]
            d = V.bold_if_significant(f"{r.d_converged_pct:+.0f}", r.p_bh)
            cells.append(f"{r.converged_pct:.0f} % (Δ {d}, {r.d_ci_low:+.0f} to {r.d_ci_high:+.0f}; BH p {r.p_bh:.2f}; "
                         f"median {episodes(r.episodes_to_converge_median, 250)})")
        lines.append(f"| {switch} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def render_mc_ablation_on() -> str:
    """outputs/authors_code/mountain_car/ablation.csv."""
    return _ablation_table("outputs/authors_code/mountain_car/ablation.csv", "on, from `paper_text`")


def render_mc_ablation_off() -> str:
    """outputs/authors_code/mountain_car/ablation_off.csv."""
    return _ablation_table("outputs/authors_code/mountain_car/ablation_off.csv", "back, from `authors_code`")


def render_mc_printout() -> str:
    """outputs/authors_code/mountain_car/printout_summary.csv."""
    t = csv("outputs/authors_code/mountain_car/printout_summary.csv").set_index("measure")
    label = {"goal_episodes": "goal episodes of 250, mean", "first100": "mean return, first 100 episodes",
             "episodes_to_converge": "episodes to converge, all runs, median",
             "last_return": "last episode's return, mean"}
    lines = ["| measure | notebook (10 runs) | ours (50 seeds, 95 % CI) | Mann-Whitney U, two-sided p | ours: the five "
             "disjoint 10-seed groups | verdict |", "|---|---|---|---|---|---|"]
    for key, text in label.items():
        r = t.loc[key]
        lines.append(f"| {text} | {r.printed:.1f} | {r.ours:.1f} ({r.ci_low:.1f}, {r.ci_high:.1f}) | "
                     f"{r.mann_whitney_p:.2f} | {r.ten_seed_min:.1f}–{r.ten_seed_max:.1f} | {bold(r.verdict)} |")
    g = t.loc["goal_share_pct"]
    lines += ["", f"All episodes: the notebook reached the goal in {g.printed:.1f} % of its 2,500, this code in "
              f"{g.ours:.1f} % of 12,500. The printout: **{g.verdict}** (any measure's disagree decides)."]
    return "\n".join(lines)


def render_suite_table() -> str:
    """outputs/suite/table.md, as written."""
    return src("outputs/suite/table.md").read_text().rstrip("\n")


def render_zoo() -> str:
    """outputs/zoo_check/table.csv, each pair's verdict by the rule."""
    z = csv("outputs/zoo_check/table.csv")
    lines = ["| learner | env | env steps | ours: final evaluation, mean (95 % bootstrap CI over the 5 per-seed values shown; per seed) | "
             "the Zoo's published | verdict |", "|---|---|---|---|---|---|"]
    for _, r in z.iterrows():
        x = np.array([float(v) for v in str(r.per_seed).split()])
        lo, hi = stats.bootstrap_mean_ci(x)
        v = V.verdict(r.zoo_mean, lo, hi, V.RETURN_MARGIN_SHARE * abs(r.zoo_mean))
        lines.append(f"| {r.algo.upper()} | {r.env_id} | {r.env_steps:,} | {r.final_eval_mean:.1f} ({lo:.1f}–{hi:.1f}; "
                     f"{', '.join(f'{v_:g}' for v_ in x)}) | {r.zoo_mean:.1f} ± {r.zoo_std:.1f} | {bold(v)} |")
    return "\n".join(lines)


BLOCKS = {"paper": render_paper, "rule": render_rule, "suite": render_suite, "suite-findings": render_suite_findings,
          "timing-suite": render_timing_suite, "timing-paper": render_timing_paper,
          "gridworld-why": render_gridworld_why, "mc-why": render_mc_why, "mc-table1": render_mc_table1,
          "mc-ablation-on": render_mc_ablation_on, "mc-ablation-off": render_mc_ablation_off,
          "suite-table": render_suite_table, "zoo": render_zoo, "mc-printout": render_mc_printout}
# Each document and the blocks it must hold (a block removed is an error, not a pass).
DOCS = {"README.md": ["rule", "paper", "gridworld-why", "mc-why", "suite", "suite-findings", "timing-suite"],
        "docs/results.md": ["rule", "paper", "mc-printout", "mc-table1", "mc-ablation-on", "mc-ablation-off"],
        "docs/suite.md": ["suite-table", "zoo"],
        "docs/reproducing.md": ["timing-paper"],
        "docs/theory.md": ["gap.prop1_pbrs_shift", "relgap.thm1_lookahead", "gap.prop3_lookback_add_back"]}
BLOCK = re.compile(r"<!-- claims:(?P<name>[\w.-]+) -->(?P<body>.*?)<!-- /claims:(?P=name) -->", re.S)


def render_wall(study: str) -> str:
    """``wall.<study>``: outputs/<study>/MANIFEST's wall_time_s (a "." in the name is a "/")."""
    return f"{manifest_seconds(f'outputs/{study}/MANIFEST'):,} s"


def render_etc(study: str, scheme: str) -> str:
    """``etc.<study>.<scheme>``: episodes to converge, all runs, median [IQR] of one scheme's row of
    outputs/<study>/convergence_table.csv (the table must hold one row for it)."""
    t = csv(f"outputs/{study}/convergence_table.csv")
    r = t[t["scheme.name"] == scheme]
    if len(r) != 1:
        raise NoSource(f"outputs/{study}/convergence_table.csv: {len(r)} rows for scheme {scheme}")
    r = r.iloc[0]
    return (f"{episodes(r.episodes_to_converge_median, r.episodes)} [{episodes(r.episodes_to_converge_q25, r.episodes)}, "
            f"{episodes(r.episodes_to_converge_q75, r.episodes)}]")


def render(name: str) -> str:
    """The text of block ``name``: a fixed block of ``BLOCKS`` or a parametrised one: ``wall.<study>``,
    ``etc.<study>.<scheme>``, ``gap.<check>`` / ``relgap.<check>`` (outputs/theory/<check>.json)."""
    kind, _, rest = name.partition(".")
    if kind == "wall" and rest:
        return render_wall(rest.replace(".", "/"))
    if kind in ("gap", "relgap") and rest:
        g = js(f"outputs/theory/{rest}.json")
        return sci(g["gap"] if kind == "gap" else g["relative_gap"])
    if kind == "etc" and rest.count(".") >= 1:
        study, scheme = rest.rsplit(".", 1)
        return render_etc(study.replace(".", "/"), scheme)
    return BLOCKS[name]()


def _wrap(name: str, text: str) -> str:
    inline = "\n" not in text
    return f"<!-- claims:{name} -->{text}<!-- /claims:{name} -->" if inline else \
        f"<!-- claims:{name} -->\n{text}\n<!-- /claims:{name} -->"


def fill(text: str) -> str:
    """``text`` with every block replaced by its rendering (an unknown block name raises KeyError)."""
    return BLOCK.sub(lambda m: _wrap(m["name"], render(m["name"])), text)


def check(docs: Path) -> list[str]:
    """Every problem: a source missing, a document or block missing, a block that differs."""
    problems = []
    for rel, wanted in DOCS.items():
        path = docs / rel
        if not path.is_file():
            problems.append(f"{rel}: missing")
            continue
        text = path.read_text()
        found = [m for m in BLOCK.finditer(text)]
        problems += [f"{rel}: block {n!r} missing" for n in wanted if n not in {m["name"] for m in found}]
        for m in found:
            try:
                want = _wrap(m["name"], render(m["name"]))
            except KeyError:
                problems.append(f"{rel}: block {m['name']!r} is no claim this script renders")
                continue
            except NoSource as exc:
                problems.append(f"{rel}: block {m['name']!r} has no source: {exc}")
                continue
            if m[0] != want:
                problems.append(f"{rel}: block {m['name']!r} differs from its sources (python scripts/claims.py)")
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--docs", type=Path, default=ROOT)
    parser.add_argument("--stdin", action="store_true", help="fill the blocks of stdin's markdown, to stdout")
    args = parser.parse_args(argv)
    if args.stdin:
        sys.stdout.write(fill(sys.stdin.read()))
        return 0
    if args.check:
        problems = check(args.docs)
        for line in problems:
            print(line)
        print("claims: every block matches its sources" if not problems else f"claims: {len(problems)} problem(s)")
        return 1 if problems else 0
    for rel in DOCS:
        path = args.docs / rel
        path.write_text(fill(path.read_text()))
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
