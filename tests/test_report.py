"""The report on synthetic run folders whose answers can be checked by hand."""

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from pba_bench.errors import NoRunsError
from pba_bench.report import report


def make_run(root, env="puddle_jump", scheme="none", seed=0, p_jump=0.2, first100=100.0, converged=False,
             etc=None, curve=(1.0, 2.0, 3.0), success=0.5, lr_actor=0.2):
    run = root / f"{env}-{scheme}-p{p_jump}-lr{lr_actor}-s{seed}"
    run.mkdir(parents=True)
    env_cfg = {"name": env, "p_jump": p_jump} if env == "puddle_jump" else {"name": env, "action_cost": 0.1}
    OmegaConf.save(OmegaConf.create({"env": env_cfg, "scheme": {"name": scheme}, "algo": {"name": "ac_tabular", "lr_actor": lr_actor},
                                     "seed": seed, "episodes": len(curve), "task": "train", "name": "x"}),
                   run / "config.yaml")
    pd.DataFrame({"episode": range(1, len(curve) + 1), "env_return": curve, "shaped_return": curve,
                  "length": 1, "reached_goal": True}).to_csv(run / "curve.csv", index=False)
    (run / "summary.json").write_text(json.dumps({
        "status": "ok", "episodes": len(curve), "env_steps": len(curve), "mean_return_first_100": first100,
        "success_rate_last_50": success, "converged": converged, "episodes_to_converge": etc,
        "timing": {"wall_s": 1.0, "steps_per_s": 3.0}}))
    return run


@pytest.fixture
def two_schemes(tmp_path):
    # none: returns 10, 20, 30, converged 1 of 3; back: 40, 50, 60, converged 2 of 3.
    for seed, (ret, conv, etc) in enumerate([(10, False, None), (20, True, 2), (30, False, None)]):
        make_run(tmp_path, scheme="none", seed=seed, first100=ret, converged=conv, etc=etc,
                 curve=(seed, seed + 1.0, seed + 2.0))
    for seed, (ret, conv, etc) in enumerate([(40, True, 1), (50, True, 3), (60, False, None)]):
        make_run(tmp_path, scheme="back", seed=seed, first100=ret, converged=conv, etc=etc, curve=(5.0, 5.0, 5.0))
    return tmp_path


def test_convergence_table_by_hand(two_schemes):
    report([two_schemes], two_schemes)
    table = pd.read_csv(two_schemes / "convergence_table.csv").set_index("scheme.name")
    assert table.loc["back", "runs"] == 3 and table.loc["back", "converged"] == 2
    assert table.loc["back", "converged_pct"] == pytest.approx(200 / 3)
    # Wilson 95 % for 2 of 3: (0.2077, 0.9385); for 1 of 3: (0.0615, 0.7923).
    assert table.loc["back", "converged_ci_low_pct"] == pytest.approx(20.77, abs=0.01)
    assert table.loc["back", "converged_ci_high_pct"] == pytest.approx(93.85, abs=0.01)
    assert table.loc["none", "converged_ci_low_pct"] == pytest.approx(6.15, abs=0.01)
    # episodes to converge, never-converged counted as > 3 episodes: back {1, 3, >3} -> median 3.
    assert table.loc["back", "episodes_to_converge_median"] == 3
    assert table.loc["none", "episodes_to_converge_median"] == np.inf  # {2, >3, >3}
    assert table.loc["back", "mean_return_first_100"] == pytest.approx(50.0)
    low, high = table.loc["back", ["mean_return_first_100_ci_low", "mean_return_first_100_ci_high"]]
    assert 40 <= low < 50 < high <= 60
    md = (two_schemes / "convergence_table.md").read_text()
    # Hyndman-Fan type 2 over all runs: the upper quartile of {1, 3, >3} is the censored run itself, so
    # it reads "> 3" (the "lower" method gave 3 [1, 3], an interval that hid the censored run).
    assert "| back | 3 | 67 % (21–94 %) | 3 [1, > 3] |" in md
    assert "| none | 3 | 33 % (6–79 %) | > 3 [2, > 3] |" in md
    assert "all runs" in md and "never converged: > budget" in md  # the header says what is counted


def test_quantile_rule_never_puts_a_censored_run_inside_a_finite_interval():
    from pba_bench import metrics
    # even n: the median averages the two middle runs; one of them censored -> inf, never a number
    assert metrics.quantiles([10, 20, None, None], [0.25, 0.5, 0.75]).tolist() == [15.0, np.inf, np.inf]
    assert metrics.quantiles([10, 20, 30, 40], [0.25, 0.5, 0.75]).tolist() == [15.0, 25.0, 35.0]
    # odd n: an observed value; the SB3 case of the issue (3 of 10 never converged): Q75 is "> budget"
    etc = [16, 16, 17, 17, 18, 21, 25, None, None, None]
    q25, med, q75 = metrics.quantiles(etc, [0.25, 0.5, 0.75])
    assert (q25, med, q75) == (17.0, 19.5, np.inf)
    rng = np.random.default_rng(0)
    for n in range(1, 12):  # against numpy's own type 2 where nothing is censored
        x = rng.random(n)
        assert np.allclose(metrics.quantiles(x, [0.1, 0.25, 0.5, 0.9]),
                           np.percentile(x, [10, 25, 50, 90], method="averaged_inverted_cdf"))


def test_runs_csv_and_curves_by_hand(two_schemes):
    report([two_schemes], two_schemes)
    runs = pd.read_csv(two_schemes / "runs.csv")
    assert len(runs) == 6 and {"scheme.name", "seed", "mean_return_first_100", "converged"} <= set(runs.columns)
    curves = pd.read_csv(two_schemes / "curves.csv")
    none = curves[curves.group == "scheme=none"].sort_values("episode")
    assert none.mean_env_return.tolist() == [1.0, 2.0, 3.0]  # mean of seeds 0, 1, 2 shifted by episode
    assert (none.seeds == 3).all()
    assert (two_schemes / "curves.png").stat().st_size > 1000


def test_comparisons_by_hand(two_schemes):
    report([two_schemes], two_schemes)
    comp = pd.read_csv(two_schemes / "comparisons.csv")
    row = comp[(comp.scheme == "back") & (comp.metric == "mean_return_first_100")].iloc[0]
    assert row["diff"] == pytest.approx(30.0)
    assert row.ci_low > 0 and row.ci_high <= 50
    # Exact permutation test: 20 splits of 6 values into 3 + 3; only the 2 extreme ones reach |diff| = 30.
    assert row.p_value == pytest.approx(0.1, abs=0.01)


def test_p_jump_figure_when_p_jump_varies(tmp_path):
    for p in (0.1, 0.5):
        for seed in range(2):
            make_run(tmp_path, scheme="back", seed=seed, p_jump=p, first100=100 * p + seed)
    report([tmp_path], tmp_path)
    points = pd.read_csv(tmp_path / "p_jump.csv")
    assert points.mean_return_first_100.tolist() == pytest.approx([10.5, 50.5])
    assert (tmp_path / "p_jump.png").is_file()


def test_learning_rate_figure_when_lr_actor_varies(tmp_path):
    for lr in (0.01, 0.2):
        for scheme in ("none", "back"):
            make_run(tmp_path, scheme=scheme, seed=0, lr_actor=lr, first100=lr * 100 + (scheme == "back"))
    report([tmp_path], tmp_path)
    points = pd.read_csv(tmp_path / "lr_actor.csv")
    assert sorted(points.group) == ["scheme=back", "scheme=back", "scheme=none", "scheme=none"]
    assert points.set_index(["group", "lr_actor"]).loc[("scheme=back", 0.2), "mean_return_first_100"] == 21.0
    assert (tmp_path / "lr_actor.png").is_file() and not (tmp_path / "p_jump.png").exists()


def test_a_key_that_follows_from_the_scheme_is_not_a_group(tmp_path):
    for scheme in ("none", "pbrs"):
        run = make_run(tmp_path, scheme=scheme)
        cfg = OmegaConf.load(run / "config.yaml")
        cfg.scheme.potential = None if scheme == "none" else "pkg:phi"
        OmegaConf.save(cfg, run / "config.yaml")
    report([tmp_path], tmp_path)
    columns = list(pd.read_csv(tmp_path / "convergence_table.csv").columns)
    assert "scheme.name" in columns and "scheme.potential" not in columns


def test_several_folders_merge_and_mixed_envs_are_reported_apart(tmp_path):
    make_run(tmp_path / "a", scheme="none", seed=0)
    make_run(tmp_path / "a", scheme="back", seed=0)
    make_run(tmp_path / "b", env="mountain_car", scheme="none", seed=0)
    out = report([tmp_path / "a", tmp_path / "b"], tmp_path / "out")
    assert out["runs"] == 3
    assert any("2 envs" in p for p in out["problems"])
    table = pd.read_csv(tmp_path / "out/convergence_table.csv")
    assert sorted(table["env.name"]) == ["mountain_car", "puddle_jump", "puddle_jump"]


def test_corrupt_curve_is_named_and_the_rest_reported(tmp_path):
    make_run(tmp_path, scheme="none", seed=0)
    bad = make_run(tmp_path, scheme="none", seed=1)
    (bad / "curve.csv").write_text("garbage\n1,2\n")
    out = report([tmp_path], tmp_path)
    assert out["runs"] == 2 and any(p.startswith(f"{bad}: curve.csv") for p in out["problems"]), out["problems"]
    curves = pd.read_csv(tmp_path / "curves.csv")
    assert (curves.seeds == 1).all()


def test_no_runs():
    with pytest.raises(NoRunsError):
        report(["/nonexistent/folder"], "/tmp/unused-report")


@pytest.mark.slow  # end to end through subprocesses (pytest -m slow; .ci/run runs it)
def test_report_cli_on_bad_input_is_clear(tmp_path):
    cmd = [sys.executable, "-m", "pba_bench.report.cli"]
    empty = subprocess.run([*cmd, str(tmp_path)], capture_output=True, text=True)
    assert empty.returncode == 2 and "no complete training runs" in empty.stderr and "Traceback" not in empty.stderr
    make_run(tmp_path, scheme="none", seed=0)
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken/summary.json").write_text("{not json")
    ok = subprocess.run([*cmd, str(tmp_path)], capture_output=True, text=True)
    assert ok.returncode == 0 and "unreadable" in ok.stderr and "Traceback" not in ok.stderr
    assert (tmp_path / "convergence_table.md").is_file()


def test_seed_filter_and_gzip_packed_curves(two_schemes):
    import gzip

    for curve in two_schemes.rglob("curve.csv"):
        curve.with_name("curve.csv.gz").write_bytes(gzip.compress(curve.read_bytes(), mtime=0))
        curve.unlink()
    out = report([two_schemes], two_schemes / "first2", seeds=(0, 1))
    assert out["runs"] == 4 and not out["problems"]
    table = pd.read_csv(two_schemes / "first2/convergence_table.csv").set_index("scheme.name")
    assert table.loc["back", "mean_return_first_100"] == pytest.approx(45.0)  # seeds 0, 1: 40, 50
