"""Potentials from config: resolved by name, checked, used by every trainer; the fast path is exact."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest

from pba_bench import paper_potentials as pp
from pba_bench import potentials
from pba_bench.config import AcNNConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.errors import ConfigError, PotentialError
from pba_bench.potentials import Potential

MY_POTENTIALS = """
import math

def zero(obs, info):
    return 0.0

def zero_advice(obs, action, info):
    return 0.0

def column(obs, info):          # reads the true state the gridworld puts in info
    return info["state"][0] / 10

def nan_at_start(obs, info):
    return math.nan
"""


def test_mountain_car_vectorized_call_equals_single_calls():
    rng = np.random.default_rng(0)
    obs = rng.uniform([-1.2, -0.07], [0.6, 0.07], size=(500, 2)).astype(np.float32)
    obs[:50, 1] = 0.0  # standing still: a*v = 0 is not "along the velocity"
    actions = rng.uniform(-1, 1, size=(500, 1)).astype(np.float32)
    pbrs, pba = Potential("p", "state", pp.mountain_car_pbrs), Potential("p", "action", pp.mountain_car_pba)
    assert np.array_equal(pbrs.many(obs, None, {}), [pbrs(obs[i], {}) for i in range(500)])
    advice = pba.many(obs, actions, {})
    assert np.array_equal(advice, [pba(obs[i], {}, actions[i]) for i in range(500)])
    assert set(np.unique(advice)) == {0.0, 1.0} and (advice[:50] == 0).all()


def test_a_vectorized_potential_is_called_once_for_all_rows():
    calls = []

    @potentials.vectorized
    def counted(obs, info):
        calls.append(len(obs))
        return pp.mountain_car_pbrs(obs, info)

    Potential("p", "state", counted).many(np.zeros((7, 2)), None, {})
    assert calls == [7]
    calls.clear()
    Potential("p", "state", lambda obs, info: counted(obs[None], info)[0]).many(np.zeros((7, 2)), None, {})
    assert calls == [1] * 7  # an unmarked function: one call per row


def test_batched_trainer_gives_the_same_run_with_or_without_the_vectorized_path():
    from pba_bench.trainers import ac_nn

    def per_agent(fn):  # the same function without the @vectorized mark
        return lambda *args: fn(*args)

    members = []
    for i, name in enumerate(["pbrs", "ahead", "back"]):
        fn = pp.mountain_car_pbrs if name == "pbrs" else pp.mountain_car_pba
        kind = "state" if name == "pbrs" else "action"
        members.append((name, Potential(f"fast:{name}", kind, fn), Potential(f"slow:{name}", kind, per_agent(fn)), i))
    env, algo = MountainCarConfig(max_episode_steps=300), AcNNConfig()
    fast = ac_nn.train_batch(env, [ac_nn.Member(potentials.Scheme(n, f), algo, s) for n, f, _, s in members], 2)
    slow = ac_nn.train_batch(env, [ac_nn.Member(potentials.Scheme(n, p), algo, s) for n, _, p, s in members], 2)
    for a, b in zip(fast, slow):
        for key in a.curve:
            assert np.array_equal(a.curve[key], b.curve[key]), key


def test_resolve_accepts_colon_or_dot_and_rejects_bad_names_and_signatures():
    assert potentials.resolve("pba_bench.paper_potentials:puddle_jump_pbrs", "state").fn is pp.puddle_jump_pbrs
    assert potentials.resolve("pba_bench.paper_potentials.puddle_jump_pba", "action").fn is pp.puddle_jump_pba
    with pytest.raises(ConfigError, match="scheme.potential=nope:phi cannot be imported"):
        potentials.resolve("nope:phi", "state")
    with pytest.raises(ConfigError, match=r"takes \(obs, action, info\)"):
        potentials.resolve("pba_bench.paper_potentials:puddle_jump_pbrs", "action")
    with pytest.raises(ConfigError, match="keyword arguments"):
        potentials.resolve("pba_bench.paper_potentials:puddle_jump_pbrs", "state", {"advice_high": 1.0})


def test_a_non_finite_or_non_scalar_value_names_the_key_and_the_value():
    with pytest.raises(PotentialError, match=r"scheme.potential=x:y returned nan"):
        Potential("x:y", "state", lambda obs, info: float("nan"))(0, {})
    with pytest.raises(PotentialError, match="non-scalar"):
        Potential("x:y", "state", lambda obs, info: [1.0, 2.0])(0, {})
    with pytest.raises(PotentialError, match=r"scheme.potential=x:y raised TypeError: .* \(obs, action, info\)"):
        Potential("x:y", "action", lambda obs, info, scale=1.0: info["state"])(0, {}, 3)  # a PBRS function as PBA
    with pytest.raises(PotentialError, match="returned inf"):
        Potential("x:y", "state", pp.mountain_car_pbrs).many(np.array([[np.inf, 0.0]]), None, {})


@pytest.fixture(scope="module")
def my_potentials(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mine")
    (folder / "my_potentials.py").write_text(textwrap.dedent(MY_POTENTIALS))
    return folder


def run_cli(cwd, pythonpath, *args, check=True):
    cwd.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "PYTHONPATH": f"{pythonpath}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    proc = subprocess.run([sys.executable, "-m", "pba_bench.cli", "episodes=15", "env.max_episode_steps=80", *args],
                          cwd=cwd, env=env, capture_output=True, text=True)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def train_here(run_dir, pythonpath, monkeypatch, *args):
    """One run composed from ``args`` as the CLI would, trained in this process (the CLI path itself
    is the other tests'); returns its curve."""
    from composing import compose

    from pba_bench import runner

    monkeypatch.syspath_prepend(str(pythonpath))
    runner.run(compose(["episodes=15", "env.max_episode_steps=80", *args]), run_dir)
    return pd.read_csv(run_dir / "curve.csv")


def test_user_potentials_from_config_drive_the_trainer(tmp_path, my_potentials, monkeypatch):
    none, pbrs0, back0 = (train_here(tmp_path / tag, my_potentials, monkeypatch, *args) for args, tag in [
        (["scheme=none"], "none"), (["scheme=pbrs", "scheme.potential=my_potentials:zero"], "pbrs"),
        (["scheme=back", "scheme.potential=my_potentials:zero_advice"], "back")])
    # F = 0 everywhere: exactly the unshaped run, curve for curve
    assert none.equals(pbrs0) and none.equals(back0)
    shaped = train_here(tmp_path / "col", my_potentials, monkeypatch, "scheme=pbrs", "scheme.potential=my_potentials:column")
    assert not shaped["shaped_return"].equals(shaped["env_return"])  # info["state"] reached the potential


def test_potential_kwargs_reach_the_paper_potential(tmp_path, my_potentials, monkeypatch):
    a = train_here(tmp_path / "a", my_potentials, monkeypatch, "scheme=pbrs")
    b = train_here(tmp_path / "b", my_potentials, monkeypatch, "scheme=pbrs", "+scheme.potential_kwargs.u1=0.5")
    assert not a["shaped_return"].equals(b["shaped_return"])


def test_a_non_finite_user_potential_is_one_line_before_training(tmp_path, my_potentials):
    proc = run_cli(tmp_path, my_potentials, "scheme=pbrs", "scheme.potential=my_potentials:nan_at_start", check=False)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "scheme.potential=my_potentials:nan_at_start returned nan" in lines[0], proc.stderr
    assert not list(tmp_path.rglob("curve.csv")) and not list(tmp_path.rglob("summary.json"))
