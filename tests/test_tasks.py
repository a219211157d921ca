"""The task specs (pba_bench.tasks): every experiment has its preset, runs on a built Run through its
entry, reads in one line, and is refused in one line on an env that lacks what it needs; the lists
that once repeated task names derive from the entries."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from composing import compose
from omegaconf import OmegaConf

from pba_bench import build, config, runner, tasks
from pba_bench.errors import ConfigError
from pba_bench.trainers import registry

ROOT = Path(__file__).resolve().parents[1]
# A small run of each experiment: (overrides, a key its summary must hold).
SMALL = {
    "soft_q_equivalence": (["env.alias=false", "episodes=20"], "max_abs_delta_q_gap"),
    "wiewiora_equivalence": (["env.alias=false", "episodes=20", "algo=expected_sarsa"], "ahead"),
    "exact": ([], "j_star_mdp"),
}


def test_every_experiment_has_its_preset_and_every_preset_its_entry():
    presets = {p.stem: OmegaConf.load(p) for p in (ROOT / "conf/experiment").glob("*.yaml")}
    assert set(presets) == set(tasks.EXPERIMENTS) == set(SMALL)
    for name, preset in presets.items():
        assert preset.task == name
    assert tasks.NAMES[0] == tasks.TRAIN and not hasattr(config, "TASKS")


@pytest.mark.parametrize("name", tasks.NAMES)
def test_each_entry_is_consistent(name):
    t = tasks.spec(name)
    assert t.summary and "\n" not in t.summary and set(t.needs) <= set(tasks.NEEDS)
    assert (t.run is None) == (name == tasks.TRAIN) == (t.one_line is None)
    served = [a for a, s in registry.ALGOS.items() if name in (*s.tasks, "exact")]
    assert served, f"no learner serves task={name}"


@pytest.mark.parametrize("name", tasks.EXPERIMENTS)
def test_each_experiment_runs_on_a_run_and_reads_in_one_line(name, tmp_path):
    overrides, key = SMALL[name]
    summary = runner.run(compose([f"experiment={name}", *overrides]), tmp_path / name)
    assert summary["task"] == name and key in summary and "timing" in summary
    assert json.loads((tmp_path / name / "summary.json").read_text())["task"] == name
    line = runner.one_line(summary)
    assert line == tasks.spec(name).describe(summary) and line.strip()
    if name == "wiewiora_equivalence":  # Expected SARSA's pairs hold exactly (docs/theory.md)
        assert summary["algo"] == "expected_sarsa"
        for pair in ("pbrs", "ahead"):
            assert summary[pair]["actions_agree"] and summary[pair]["max_abs_delta_q_gap"] < 1e-9


@pytest.mark.parametrize("name", [n for n in tasks.EXPERIMENTS if tasks.spec(n).needs])
def test_an_env_without_what_the_experiment_needs_is_one_line(name):
    need = tasks.spec(name).needs[0]
    # FrozenLake has a tabular model but no exact analysis; the corridor (a user's finite env) no model
    cfg = compose([f"experiment={name}", "env=frozen_lake_8x8"]) if need == "exact_analysis" else compose([f"experiment={name}", "env=gym",
                                                  "env.id=pba_bench.examples.corridor:Corridor-v0",
                                                  "scheme.state_potential=pba_bench.examples.corridor:closer",
                                                  "scheme.action_potential=pba_bench.examples.corridor:go_right"])
    expected = r"^env=\w+( env.id=\S+)? is not allowed: " + ("one of" if need == "exact_analysis" else tasks.NEED_TEXT[need].replace(
        "(", r"\(").replace(")", r"\)")) + f".* for experiment={name}$"
    with pytest.raises(ConfigError, match=expected):
        build.check(cfg)


def test_an_unknown_task_is_one_line():
    with pytest.raises(ConfigError, match=r"^task=nope is not allowed: one of \['train', "):
        build.check(compose(["task=nope"]))
    with pytest.raises(ConfigError, match=r"^task=nope is not allowed: one of"):
        tasks.spec("nope")
