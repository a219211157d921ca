"""The algorithm layer: every learner is one ``AlgoSpec`` (``pba_bench.trainers.registry``), every
table derives from it, and the generic contract holds for each entry: bad values and unserved
schemes are one line before any work, a seed gives the same bytes, a lockstep batch equals its
members alone, a finished run is complete for a resumed sweep, and the greedy policy of a run's
final parameters is the one its evaluation episodes played."""

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from composing import ALGO_NEEDS, algo_overrides, compose, scheme_overrides

from pba_bench import build, config, files, potentials, runner, schemes, sweep
from pba_bench.errors import ConfigError
from pba_bench.trainers import evaluation
from pba_bench.trainers import registry as algos

ROOT = Path(__file__).resolve().parents[1]
CARTPOLE = ["env=gym", "env.id=CartPole-v1", "scheme.state_potential=pba_bench.examples.cartpole:upright",
            "scheme.action_potential=pba_bench.examples.cartpole:push_under_the_lean"]
TINY = ["episodes=3", "env.max_episode_steps=25"]
NAMES = list(algos.ALGOS)


def _env_of(name: str) -> list[str]:
    """An env the algo serves: the gridworld for finite-space learners, CartPole for the others."""
    return [] if algos.spec(name).observations == algos.FINITE else CARTPOLE


def _cfg(name: str, *extra: str):
    """A tiny run of the algo with the last scheme it serves (its richest)."""
    return compose([*_env_of(name), *algo_overrides(name), *scheme_overrides(algos.spec(name).schemes[-1]), *TINY,
                    *extra])


def _needs_sb3(name: str) -> None:
    if name.startswith("sb3_"):
        pytest.importorskip("stable_baselines3")


def test_the_tables_an_algo_once_lived_in_derive_from_its_entry():
    yamls = {p.stem for p in (ROOT / "conf/algo").glob("*.yaml")}
    assert yamls == set(algos.ALGOS)  # one preset per entry, one entry per preset
    for name in ("ALGO_SCHEMAS", "ALGO_SPACES", "ALGO_SCHEMES", "SB3_CLASSES"):
        assert not hasattr(config, name), f"config.{name} repeats the registry"
    assert not hasattr(build, "NUMERICS_VERSIONS") and not hasattr(build, "REPRODUCIBLE_ON")
    readme_row = next(line for line in (ROOT / "README.md").read_text().splitlines() if line.startswith("| `algo` |"))
    assert set(re.findall(r"`([a-z0-9_]+)`", readme_row)) >= set(algos.ALGOS)


@pytest.mark.parametrize("name", NAMES)
def test_each_entry_composes_and_its_record_carries_its_numerics_version(name):
    _needs_sb3(name)
    cfg = _cfg(name)
    run = build.make_run(cfg)
    assert run.algo_spec is algos.spec(name) and isinstance(run.algo, algos.spec(name).schema)
    assert f"numerics_version: {algos.spec(name).numerics_version}\n" in build.record_text(cfg)
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.seed = 1  # built once, never changed by the code it is handed to


@pytest.mark.parametrize("name", NAMES)
def test_a_scheme_an_algo_does_not_implement_is_one_line_before_any_work(name):
    _needs_sb3(name)
    for scheme in sorted(set(schemes.NAMES) - set(algos.spec(name).schemes)):
        with pytest.raises(ConfigError, match=f"^scheme={scheme} is not allowed: algo={name} supports"):
            build.check(_cfg(name, f"scheme={scheme}"))
    with pytest.raises(ConfigError, match=f"^scheme=nope is not allowed: algo={name} supports"):
        build.check(_cfg(name, "scheme.name=nope"))
    # and below the checks, a scheme no code implements is an error, never a run without a potential
    with pytest.raises(ConfigError, match="^scheme=nope is not a known scheme; allowed: none, pbrs, ahead, back"):
        potentials.for_scheme("nope", "puddle_jump")


@pytest.mark.parametrize("name", NAMES)
def test_bad_values_of_every_algo_are_one_line(name):
    _needs_sb3(name)
    with pytest.raises(ConfigError, match=r"^algo.gamma=0.0 is not allowed: 0 < gamma <= 1$"):
        build.check(_cfg(name, "algo.gamma=0.0"))
    keys = {f.name for f in dataclasses.fields(algos.spec(name).schema)}
    for key in algos.LEARNING_RATES:
        if key in keys:
            with pytest.raises(ConfigError, match=rf"^algo.{key}=-1.0 is not allowed: a finite learning rate > 0"):
                build.check(_cfg(name, f"algo.{key}=-1.0"))


@pytest.mark.parametrize("name", NAMES)
def test_the_same_seed_gives_the_same_bytes_and_a_finished_run_is_complete(name, tmp_path):
    _needs_sb3(name)
    cfg = _cfg(name, "seed=4")
    runner.run(cfg, tmp_path / "a")
    runner.run(cfg, tmp_path / "b")
    assert (tmp_path / "a" / files.CURVE).read_bytes() == (tmp_path / "b" / files.CURVE).read_bytes()
    assert sweep.is_complete(tmp_path / "a", config.plain(cfg))  # a resumed sweep skips it


@pytest.mark.parametrize("name", [n for n in NAMES if algos.spec(n).lockstep])
def test_a_lockstep_batch_equals_each_member_alone(name, tmp_path):
    members = [(config.plain(_cfg(name, f"seed={s}", f"scheme={sch}")), tmp_path / f"m{s}", [])
               for s, sch in ((0, "none"), (1, "back"), (2, "ahead"))]
    runner.run_batch(members)
    for cfg, run_dir, _ in members:
        runner.run(cfg, tmp_path / f"alone_{run_dir.name}")
        assert (run_dir / files.CURVE).read_bytes() == (tmp_path / f"alone_{run_dir.name}" / files.CURVE).read_bytes()


@pytest.mark.parametrize("name", [n for n in NAMES if algos.spec(n).greedy])
def test_the_greedy_policy_of_the_final_parameters_is_what_the_last_evaluation_played(name):
    # long enough that the policy matters: the gridworld learners reach the goal after 300 episodes,
    # CartPole's pole falls when it does (a policy read from the wrong parameters plays otherwise)
    episodes, steps = (300, 500) if algos.spec(name).observations == algos.FINITE else (3, 200)
    cfg = compose([*_env_of(name), *algo_overrides(name), *scheme_overrides(algos.spec(name).schemes[-1]),
                   f"episodes={episodes}", f"env.max_episode_steps={steps}", f"eval_every={episodes}", "eval_episodes=4"])
    run = build.make_run(cfg)
    result = run.algo_spec.train(run)
    act, for_env = run.algo_spec.greedy_policy(run, result)
    again = evaluation.run_episodes(run.env, act, run.seed, 4, for_env, run.env_spec)
    assert np.isclose(again["return"].mean(), result.evaluation["return_mean"][-1], rtol=0, atol=0)


def test_algos_without_a_greedy_policy_are_the_ones_that_save_no_policy():
    assert {n for n, s in algos.ALGOS.items() if s.greedy is None} == {"external"}
    required = {n for n, s in algos.ALGOS.items() if any(f.default == "???" for f in dataclasses.fields(s.schema))}
    assert set(ALGO_NEEDS) == required == {"external"}  # the generic tests give it the shipped example
