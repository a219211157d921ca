"""The aggregate across tasks: rliable's statistics (Agarwal et al. 2021) by hand on small matrices,
seeded intervals that repeat, and a table from runs."""

import numpy as np
import pandas as pd

from pba_bench.report import aggregate


def test_iqm_is_the_mean_of_the_middle_half_of_all_scores():
    scores = np.array([[0.0, 10.0], [1.0, 2.0], [3.0, 100.0], [4.0, 5.0]])  # 8 entries: 0 1 2 3 4 5 10 100
    assert aggregate.iqm(scores) == (2 + 3 + 4 + 5) / 4


def test_probability_of_improvement_counts_won_pairs_per_task_ties_half():
    x = np.array([[1.0, 0.0], [3.0, 0.0]])
    y = np.array([[2.0, 0.0], [2.0, 1.0]])
    # task 0: x wins (3 > 2) twice of 4 pairs -> 1/2; task 1: x's 0s tie y's 0 (two halves) and lose to 1 -> 1/4
    assert aggregate.probability_of_improvement(x, y) == (0.5 + 0.25) / 2


def test_performance_profile_is_the_share_above_each_tau():
    scores = np.array([[0.1, 0.6], [0.9, 1.2]])
    assert aggregate.profile(scores, np.array([0.0, 0.5, 1.0, 2.0])).tolist() == [1.0, 0.75, 0.25, 0.0]


def test_bootstrap_intervals_resample_within_tasks_repeat_and_bracket_the_estimate():
    rng = np.random.default_rng(3)
    scores = np.column_stack([rng.normal(0.2, 0.1, 10), rng.normal(0.8, 0.1, 10)])
    first, again = aggregate.interval(aggregate.iqm, scores), aggregate.interval(aggregate.iqm, scores)
    assert first == again and first[0] <= aggregate.iqm(scores) <= first[1]
    assert aggregate.interval(aggregate.iqm, scores, seed=1) != first
    replicate = aggregate._resample(np.random.default_rng(0), scores)
    for t in range(2):  # each task's column is drawn from its own runs only
        assert set(replicate[:, t]) <= set(scores[:, t])


def test_the_table_has_a_row_per_learner_and_scheme_over_tasks_with_the_same_runs():
    rows = []
    for task in ("A-v0", "B-v0"):
        for scheme, level in (("none", 0.2), ("back", 0.9)):
            for seed in range(4 if task == "A-v0" else 3):
                rows.append({"learner": "ac_nn", "env_id": task, "scheme.name": scheme, "seed": seed,
                             "normalised": level + 0.01 * seed})
    out = aggregate.aggregate(pd.DataFrame(rows))
    assert out[["scheme", "runs_per_task"]].values.tolist() == [["none", 3], ["back", 3]]  # the common 3 seeds
    back = out[out.scheme == "back"].iloc[0]
    assert back.p_improvement_over_none == 1.0 and back.iqm > 0.85 and np.isnan(out.iloc[0].p_improvement_over_none)


def test_a_task_whose_rule_counts_successes_scores_1_at_its_registered_reward_threshold():
    with_threshold = pd.DataFrame({"env_id": ["CartPole-v1"] * 2, "converge_threshold": [475.0, 475.0]})
    assert aggregate.top_score(with_threshold) == 475.0
    successes = pd.DataFrame({"env_id": ["MountainCarContinuous-v0"], "converge_threshold": [np.nan]})
    assert aggregate.top_score(successes) == 90.0  # gymnasium's registered "solved"
    assert np.isnan(aggregate.top_score(pd.DataFrame({"env_id": ["Pendulum-v1"], "converge_threshold": [None]})))
    assert aggregate.top_score(pd.DataFrame({"env_id": ["MountainCarContinuous-v0"]})) == 90.0


def test_a_folder_without_runs_is_one_line_not_a_traceback(tmp_path, capsys):
    import pytest

    (tmp_path / "none").mkdir()  # a folder without runs (a missing one: "no such folder", test_reliability.py)
    with pytest.raises(SystemExit) as stop:
        aggregate.main([str(tmp_path / "none"), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert stop.value.code == 2 and err.count("\n") == 0 and "error: no complete training runs" in err
