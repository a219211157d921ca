"""The advice experiments' report (pba_bench.report.advice): optimal start actions from the exact
model, learner and advice labels, and the table from runs on disk."""

import pytest
from composing import compose

from pba_bench import runner
from pba_bench.report import advice


def test_the_optimal_start_actions_come_from_the_exact_model():
    # toy: up reaches (1,1), one step from the goal; right leads behind the wall; down/left stay
    assert advice.optimal_start_actions("pba_bench/AdviceToy-v0", 0.3) == {0}
    # 20x20: every shortest path goes right or down, both equally
    assert advice.optimal_start_actions("pba_bench/AdviceGrid-v0", 0.99) == {1, 2}


@pytest.mark.parametrize("scheme, acts_on, path, learner, label", [
    ("none", "q", None, advice.LEARNERS[0], "none"),
    ("dpba", "q", "m:toy_bad", advice.LEARNERS[1], "bad"),
    ("dpba", "q_plus_phi", "m:grid_good", advice.LEARNERS[2], "good"),
    ("pies", "q", "m:toy_good", advice.LEARNERS[3], "good"),
])
def test_learner_and_advice_labels(scheme, acts_on, path, learner, label):
    row = {"scheme.name": scheme, "scheme.acts_on": acts_on, "scheme.advice_reward": path}
    assert advice.learner(row) == learner and advice.advice(row) == label


def test_the_table_from_runs_on_disk(tmp_path):
    base = ["env=advice_toy", "algo.gamma=0.3", "episodes=30"]
    for seed in (0, 1):
        runner.run(compose([*base, "scheme=none", f"seed={seed}"]), tmp_path / "sarsa" / str(seed))
        runner.run(compose([*base, "scheme=dpba", "scheme.advice_reward=pba_bench.examples.advice_grids:toy_bad",
                            f"seed={seed}"]), tmp_path / "dpba" / str(seed))
    written = advice.write([tmp_path / "sarsa", tmp_path / "dpba"], tmp_path / "out")
    assert [p.name for p in written] == ["table.csv", "table.md", "AdviceToy-v0.png"]
    runs, curves = advice.per_run([tmp_path / "sarsa", tmp_path / "dpba"])
    table = advice.table(runs).set_index("learner")
    assert list(table["runs"]) == [2, 2]
    for name, g in runs.groupby("learner"):
        share = 100 * sum(int(curves[r]["start_greedy"].iloc[-1]) == 0 for r in g["run"]) / len(g)
        assert table.loc[name, "start_optimal_pct"] == share
        assert table.loc[name, "steps_last_10"] == pytest.approx(
            sum(curves[r]["length"].iloc[-10:].mean() for r in g["run"]) / len(g))
