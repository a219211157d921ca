"""The scheme specs (pba_bench.schemes): each entry is consistent with the rule, the wrappers, the
potentials and the learners that implement it, and the lists and branches that once repeated
scheme names now derive from the entries."""

from __future__ import annotations

import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from composing import compose, scheme_overrides

from pba_bench import build, potentials, schemes, shaping
from pba_bench.errors import ConfigError
from pba_bench.trainers import episodes, registry
from pba_bench.trainers.spec import load

ROOT = Path(__file__).resolve().parents[1]
NAMES = list(schemes.NAMES)


def test_the_names_are_the_config_groups_and_the_baseline_shapes_nothing():
    assert {p.stem for p in (ROOT / "conf/scheme").glob("*.yaml")} == set(schemes.NAMES)
    base = schemes.spec(schemes.BASELINE)
    assert base.potential == "none" and base.applied_by == "nobody" and base.td_form == "none" and not base.shapes
    assert schemes.FIXED + schemes.LEARNED == tuple(n for n in schemes.NAMES if n in schemes.FIXED + schemes.LEARNED)
    with pytest.raises(ConfigError, match=r"^scheme=nope is not allowed: one of none, pbrs, ahead, back, dpba, pies$"):
        schemes.spec("nope")


@pytest.mark.parametrize("name", NAMES)
def test_each_entry_is_consistent(name):
    s = schemes.spec(name)
    assert s.potential in schemes.POTENTIALS and s.applied_by in schemes.APPLIERS and s.td_form in schemes.TD_FORMS
    assert s.learned == (s.potential == "advice")  # a learned potential is learned from an advice reward
    assert (s.wrapper is not None) == (s.applied_by == "wrapper")
    assert (s.applied_by == "nobody") == (s.potential == "none")
    assert s.summary and "\n" not in s.summary
    if s.wrapper:
        assert issubclass(load(s.wrapper), gym.Wrapper)
    assert any(name in a.schemes for a in registry.ALGOS.values()), f"no learner implements scheme={name}"
    if s.applied_by == "learner":  # a learner that only sees rewards cannot run it
        assert name not in registry.spec("sb3_a2c").schemes and name not in schemes.WRAPPABLE


@pytest.mark.parametrize("name", NAMES)
def test_what_it_needs_is_what_the_potentials_and_the_config_ask_for(name):
    s = schemes.spec(name)
    if s.potential in ("state", "action"):
        assert potentials.kind_of(name) == s.potential
        assert potentials.for_scheme(name, "puddle_jump").kind == s.potential
    else:
        assert potentials.for_scheme(name, "puddle_jump") is None
    if s.potential == "advice":  # one line naming the key, before any work
        cfg = compose(["algo=sarsa", f"scheme={name}", "episodes=2"])
        with pytest.raises(ConfigError, match=r"^scheme.advice_reward=None is not allowed"):
            build.check(cfg)
    build.check(compose(["algo=sarsa", *scheme_overrides(name), "episodes=2"]))


@pytest.mark.parametrize("form", schemes.TD_FORMS)
def test_each_td_form_is_the_rule_of_shaped_td_by_hand(form):
    """F of each code against the paper's definitions (Sec. III-C, eqs. 1-2), one transition by hand."""
    code = shaping.SCHEMES.index(form)
    r, gamma, phi_s, phi_next, phi_sa, phi_next_sa, phi_prev = 1.0, 0.9, 2.0, 3.0, 0.5, 0.25, 4.0
    shaped, delta, target = shaping.shaped_td.py_func(code, r, gamma, False, phi_s, phi_next, phi_sa, phi_next_sa,
                                                      phi_prev, 0.0, 0.0)
    expected = {"none": 0.0, "pbrs": gamma * phi_next - phi_s, "ahead": gamma * phi_next_sa - phi_sa,
                "back": phi_sa - phi_prev / gamma}[form]
    assert shaped - r == pytest.approx(expected, abs=1e-15)
    assert target == pytest.approx(delta + (phi_sa if form == "ahead" else 0.0), abs=1e-15)


@pytest.mark.parametrize("name", NAMES)
def test_the_compiled_codes_line_up_with_the_entries(name):
    """shaping's codes are the td forms'; td_control's scheme codes index NAMES and its rule takes the
    entry's td form and learned flag (the codes once had to be kept in step by hand)."""
    from pba_bench.envs.gym_env import GymConfig
    from pba_bench.trainers import run as run_
    from pba_bench.trainers import td_control

    s = schemes.spec(name)
    assert shaping.scheme_id(name) == s.td_code == shaping.SCHEMES.index(s.td_form)
    assert td_control.SCHEMES == schemes.NAMES
    from pba_bench.envs.puddle_jump import PuddleJumpConfig

    env = GymConfig(id="pba_bench/AdviceToy-v0") if s.learned else PuddleJumpConfig()
    scheme = potentials.Scheme(name, advice=potentials.resolve_advice("pba_bench.examples.advice_grids:toy_good")) \
        if s.learned else potentials.as_scheme(name, env)
    rule = td_control.rule_of(run_.of(env, scheme, td_control.TdControlConfig(), 0, 1))
    assert (rule.scheme, rule.td_code, rule.learned) == (schemes.NAMES.index(name), s.td_code, s.learned)


@pytest.mark.parametrize("name", [n for n in NAMES if schemes.spec(n).applied_by != "learner"])
def test_a_wrapped_scheme_shapes_a_recorded_env_with_its_entrys_wrapper(name):
    from pba_bench.envs import registry as env_registry
    from pba_bench.envs.puddle_jump import PuddleJumpConfig

    env_cfg = PuddleJumpConfig()
    recorded = episodes.make_recorded_env(env_cfg, env_registry.spec("puddle_jump"),
                                          potentials.as_scheme(name, env_cfg), 0.9)
    wrapper = schemes.spec(name).wrapper
    every = [load(s.wrapper) for s in schemes.SCHEMES.values() if s.wrapper]
    if wrapper:
        assert isinstance(recorded.env, load(wrapper))
    else:
        assert not any(isinstance(recorded.env, cls) for cls in every)
    recorded.reset(seed=0)
    _, reward, *_ = recorded.step(0)
    assert np.isfinite(reward)


# The modules the issue named for repeating scheme names; none compares a scheme's name to a literal now.
DERIVED = ("pba_bench/shaping.py", "pba_bench/potentials.py", "pba_bench/trainers/registry.py",
           "pba_bench/trainers/episodes.py", "pba_bench/trainers/sb3.py", "pba_bench/trainers/external.py",
           "pba_bench/trainers/soft_q/loop.py", "pba_bench/exact.py", "pba_bench/report/suite.py")


@pytest.mark.parametrize("path", DERIVED)
def test_no_list_or_branch_repeats_a_scheme_name(path):
    text = (ROOT / path).read_text()
    names = "|".join(schemes.NAMES)
    branches = re.findall(rf"""(?:scheme|name)[\w.\]\[]*\s*(?:==|!=|in|not in)\s*\(?["']({names})["']""", text)
    tuples = re.findall(rf"""\(\s*["'](?:{names})["']\s*,\s*["'](?:{names})["']""", text)
    assert not branches and not tuples, (path, branches, tuples)
