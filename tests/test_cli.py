"""The ``pba-bench`` CLI end to end in subprocesses, plus the range rewrite and bad input."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from omegaconf import OmegaConf

from pba_bench.cli import rewrite_ranges
from pba_bench.errors import ConfigError

TINY = ["episodes=3", "env.max_episode_steps=60"]


def cli(tmp_path, *args, check=True):
    proc = subprocess.run([sys.executable, "-m", "pba_bench.cli", *args], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_range_rewrite():
    assert rewrite_ranges(["-m", "seed=0-3"]) == ["-m", "seed=0,1,2,3"]
    assert rewrite_ranges(["seed=0-2,7,9-10"]) == ["seed=0,1,2,7,9,10"]
    assert rewrite_ranges(["seed=range(0,10)", "seed=0,1"]) == ["seed=range(0,10)", "seed=0,1"]
    assert rewrite_ranges(["name=2024-01", "env.p_jump=0.1"]) == ["name=2024-01", "env.p_jump=0.1"]
    with pytest.raises(ConfigError, match="seed=5-2"):
        rewrite_ranges(["seed=5-2"])


def test_single_run_writes_complete_run_dir(tmp_path):
    proc = cli(tmp_path, *TINY, "hydra.run.dir=run")
    run = tmp_path / "run"
    assert {"config.yaml", "curve.csv", "summary.json", ".hydra"} <= {p.name for p in run.iterdir()}
    assert (run / ".hydra" / "overrides.yaml").is_file()
    curve = pd.read_csv(run / "curve.csv")
    assert list(curve.columns) == ["episode", "env_return", "shaped_return", "length", "reached_goal"]
    assert list(curve.episode) == [1, 2, 3]
    summary = json.loads((run / "summary.json").read_text())
    for key in ("episodes", "mean_return_first_100", "success_rate_last_50", "converged",
                "episodes_to_converge", "env_steps", "timing"):
        assert key in summary
    assert summary["episodes"] == 3 and summary["env_steps"] == curve.length.sum()
    assert set(summary["timing"]) == {"wall_s", "steps_per_s"}
    resolved = OmegaConf.load(run / "config.yaml")
    assert resolved.scheme.name == "back" and resolved.episodes == 3  # default job: look-back PBA
    assert "puddle_jump back ac_tabular seed=0" in proc.stdout
    assert not list(run.glob(".*.tmp"))


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_same_config_and_seed_give_identical_curve_bytes(tmp_path):
    cli(tmp_path, "episodes=20", "seed=3", "hydra.run.dir=a")
    cli(tmp_path, "episodes=20", "seed=3", "hydra.run.dir=b")
    assert (tmp_path / "a/curve.csv").read_bytes() == (tmp_path / "b/curve.csv").read_bytes()


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_multirun_of_four(tmp_path):
    proc = cli(tmp_path, "-m", "scheme=none,pbrs", "seed=0-1", *TINY, "name=four")
    sweep = tmp_path / "outputs/sweeps/four"
    runs = sorted(p.parent.name for p in sweep.glob("*/summary.json"))
    assert runs == [f"env.max_episode_steps=60,episodes=3,scheme={s},seed={i}" for s in ("none", "pbrs")
                    for i in (0, 1)]
    counters = re.findall(r"^(\[\d+/\d+\]) ", proc.stdout, flags=re.M)
    assert counters == ["[1/4]", "[2/4]", "[3/4]", "[4/4]"]


# Errors that Hydra or the CLI itself raises (groups, the seed-range rewrite, struct keys, a
# multirun): through the CLI, one line on stderr and nothing trained.
@pytest.mark.parametrize("args, key", [
    (["scheme=foo"], "scheme=foo"),
    (["env=nope"], "env=nope"),
    (["algo=nope"], "algo=nope"),
    (["scheme.potential_kwargs.u1=0.2"], "use +scheme.potential_kwargs.u1=0.2"),  # a new dict key needs +
    (["seed=1.5"], "seed=1.5"),
    (["seed=abc"], "seed=abc"),
    (["-m", "env.p_jump=0.1,1.5"], "env.p_jump=1.5"),
])
def test_bad_input_is_one_line_before_training(tmp_path, args, key):
    flags = [a for a in args if a.startswith("-")]
    proc = cli(tmp_path, *flags, *TINY, *[a for a in args if a not in flags], check=False)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and key in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr
    assert not proc.stdout.strip(), proc.stdout  # and no other error line on stdout (e.g. from a logger)
    assert not list(tmp_path.rglob("curve.csv"))  # nothing trained, not even the valid p_jump=0.1


# Errors of the checks every run passes before training (build.check, whose PbaBenchError the CLI
# prints as one line, as above): in-process, seconds each saved.
@pytest.mark.parametrize("args, key", [
    (["env.p_jump=1.5"], "env.p_jump=1.5"),
    (["env.p_jump=-0.1"], "env.p_jump=-0.1"),
    (["algo.lr_actor=0"], "algo.lr_actor=0"),
    (["algo.lr_critic=-1"], "algo.lr_critic=-1"),
    (["episodes=0"], "episodes=0"),
    (["env.max_episode_steps=0"], "env.max_episode_steps=0"),
    (["scheme.potential=no_such_pkg.mod:phi"], "scheme.potential=no_such_pkg.mod:phi"),
    (["scheme.potential=pba_bench.paper_potentials:no_such_function"],
     "scheme.potential=pba_bench.paper_potentials:no_such_function"),
    # look-back's default scheme needs (obs, action, info); the PBRS function takes (obs, info)
    (["scheme.potential=pba_bench.paper_potentials:puddle_jump_pbrs"],
     "scheme.potential=pba_bench.paper_potentials:puddle_jump_pbrs"),
    (["+scheme.potential_kwargs.bogus=1"], "scheme.potential=pba_bench.paper_potentials:puddle_jump_pba"),
    (["scheme.potential=math:pi"], "scheme.potential=math:pi"),  # not callable
    (["algo=sb3_a2c", "scheme=ahead"], "scheme=ahead"),
    (["algo=sb3_a2c", "+algo.hyperparams.seed=3"], "algo.hyperparams.seed=3"),
    (["algo=sb3_a2c", "+algo.hyperparams.n_step=3"], "n_step"),
    (["algo=soft_q", "scheme=ahead"], "scheme=ahead"),
    (["algo=soft_q", "scheme=pbrs", "algo.gamma=1.0"], "algo.gamma=1.0"),
    (["algo=soft_q", "scheme=pbrs", "algo.q_init=warm"], "algo.q_init=warm"),
    (["algo=soft_q", "scheme=pbrs", "scheme.terminal_potential=1.0"], "scheme.terminal_potential=1.0"),
    (["experiment=exact", "env.p_jump=0"], "env.p_jump=0"),
    (["env=mountain_car", "algo=ac_tabular"], "algo=ac_tabular"),
    (["env=mountain_car", "algo=soft_q"], "algo=soft_q"),
    (["env=mountain_car", "algo=ac_nn", "env.action_cost=-1"], "env.action_cost=-1"),
    (["env=mountain_car", "algo=ac_nn", "algo.hidden=[64,0]"], "algo.hidden=[64, 0]"),
    (["env=mountain_car", "algo=ac_nn", "algo.dtype=float16"], "algo.dtype=float16"),
    (["batch_size=0"], "batch_size=0"),
])
def test_bad_values_are_one_line_errors_of_the_checks(args, key):
    from composing import compose

    from pba_bench import build
    from pba_bench.errors import PbaBenchError

    with pytest.raises(PbaBenchError) as raised:
        build.check(compose([*TINY, *args]))
    assert "\n" not in str(raised.value) and key in str(raised.value), str(raised.value)


def test_unknown_choice_lists_valid_ones(tmp_path):
    proc = cli(tmp_path, "scheme=foo", check=False)
    assert "allowed: ahead, back, dpba, none, pbrs, pies" in proc.stderr


def test_algo_that_cannot_train_env_is_rejected():
    from composing import compose

    from pba_bench import build

    with pytest.raises(ConfigError, match=r"algo=ac_tabular is not allowed: env=mountain_car has observations Box\(2,\)"):
        build.check(compose(["env=mountain_car", "algo=ac_tabular"]))


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_experiment_soft_q_equivalence(tmp_path):
    cli(tmp_path, "experiment=soft_q_equivalence", "episodes=30", "env.p_jump=0.5", "hydra.run.dir=eq")
    s = json.loads((tmp_path / "eq/summary.json").read_text())
    assert s["task"] == "soft_q_equivalence" and s["actions_agree"] and s["max_abs_delta_q_gap"] < 1e-9
    cli(tmp_path, "experiment=soft_q_equivalence", "episodes=30", "env.p_jump=0.5",
        "scheme.terminal_potential=1.0", "hydra.run.dir=eq1")
    assert json.loads((tmp_path / "eq1/summary.json").read_text())["max_abs_delta_q_gap"] > 0.05


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_experiment_wiewiora_equivalence(tmp_path):
    proc = cli(tmp_path, "experiment=wiewiora_equivalence", "env.alias=false", "episodes=40", "algo=sarsa",
               "hydra.run.dir=ww")
    assert "pbrs: max |dQ - dQ'|" in proc.stdout and "actions agree: True" in proc.stdout
    s = json.loads((tmp_path / "ww/summary.json").read_text())
    assert s["task"] == "wiewiora_equivalence" and s["algo"] == "sarsa"
    for pair in ("pbrs", "ahead"):
        assert s[pair]["actions_agree"] and s[pair]["max_abs_delta_q_gap"] < 1e-9
    # on the aliased gridworld the look-ahead potential has no Q0 over observations: one line, no work
    proc = cli(tmp_path, "experiment=wiewiora_equivalence", "hydra.run.dir=ww_aliased", check=False)
    assert proc.returncode == 2 and "is not allowed with algo.q_init=action_potential" in proc.stderr
    assert not (tmp_path / "ww_aliased" / "summary.json").exists()


def test_experiment_exact_prints_the_memoryless_optimum(tmp_path):
    proc = cli(tmp_path, "experiment=exact", "hydra.run.dir=ex")
    assert "J* (fully observed) = 998.950000" in proc.stdout
    assert "expected episode length = 21.000000" in proc.stdout
    s = json.loads((tmp_path / "ex/summary.json").read_text())
    assert s["deterministic"] and s["certified_optimal"] and s["policy_at_aliased_observation"]["up"] == 1.0


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_mountain_car_single_run(tmp_path):
    cli(tmp_path, "env=mountain_car", "algo=ac_nn", "episodes=2", "env.max_episode_steps=40", "hydra.run.dir=mc")
    curve = pd.read_csv(tmp_path / "mc/curve.csv")
    assert list(curve.columns) == ["episode", "env_return", "shaped_return", "length", "reached_goal",
                                   "max_position", "mean_abs_action"]
    assert curve.length.tolist() == [40, 40]
    s = json.loads((tmp_path / "mc/summary.json").read_text())
    assert s["status"] == "ok" and s["episodes"] == 2 and s["converged"] is False


DEFAULT_LEARNERS = {"puddle_jump": "ac_tabular", "frozen_lake_8x8": "ac_tabular", "mountain_car": "ac_nn",
                    "mountain_car_v0": "ac_nn", "acrobot": "ac_nn", "cartpole": "ac_nn", "advice_toy": "sarsa",
                    "advice_grid": "sarsa"}


@pytest.mark.parametrize("env, learner", DEFAULT_LEARNERS.items())
def test_each_env_preset_runs_with_the_learner_it_names_and_an_explicit_algo_wins(env, learner):
    from composing import compose

    from pba_bench import build

    cfg = compose([f"env={env}"])
    assert cfg.algo.name == learner
    build.check(cfg)  # the env's own learner serves it
    other = "soft_q" if learner == "ac_tabular" else "sb3_ppo"
    assert compose([f"env={env}", f"algo={other}"]).algo.name == other
    assert compose([f"algo={other}", f"env={env}"]).algo.name == other  # wherever it stands
    if learner == "ac_nn":  # a learner that cannot serve the env is the one error
        with pytest.raises(ConfigError, match="algo=ac_tabular is not allowed: env=.* has observations Box"):
            build.check(compose([f"env={env}", "algo=ac_tabular"]))


def test_help_names_the_tool_lists_the_groups_from_the_files_and_shows_three_examples(capsys):
    from pba_bench import cli

    cli.main(["--help"])
    text = capsys.readouterr().out
    assert text.startswith("usage: pba-bench ") and "cli is powered by Hydra" not in text
    assert "_schema" not in text
    groups = cli.config_groups(Path(cli.config_dir()))
    assert groups["env"] == (sorted({*DEFAULT_LEARNERS, "gym"}), "puddle_jump")
    assert groups["scheme"] == (["ahead", "back", "dpba", "none", "pbrs", "pies"], "back")
    assert groups["hydra/launcher"][0] == ["basic", "submitit_local", "parallel", "slurm"]
    for group, (choices, _) in groups.items():
        assert f"  {group} " in text and all(c in text for c in choices)
    examples = text.split("examples:\n")[1].split("\n\n")[0].splitlines()
    assert len(examples) == 3 and all(line.strip().startswith("pba-bench") for line in examples)
    assert "cartpole, mountain_car, mountain_car_v0: ac_nn" in text.replace("\n", " ")
