"""``algo=external``: a user's own training function under the benchmark (``trainers/external.py``):
the env it gets, the results it must return and their checks, look-ahead for a learner that shapes
itself, its module's fingerprint, and a sweep from the user's own folder with resume and report."""

import json
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from composing import compose

from pba_bench import build, files, runner, sweep
from pba_bench.errors import ConfigError, LearnerError

CARTPOLE = ["env=cartpole", "algo=external"]
LEARNER = '''
import numpy as np

def train(env, *, seed, episodes, gamma, scale=1.0{extra_sig}):
    """Random actions; each episode reports what the env said, and the shaped rewards it saw."""
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    out = []
    for _ in range(episodes):
        total, env_total, t, done = 0.0, 0.0, 0, False
        while not done:
            obs, r, term, trunc, info = env.step(int(rng.integers(env.action_space.n)))
            total += r
            env_total += info.get("env_reward", r)
            t += 1
            done = term or trunc
        out.append({{"env_return": env_total, "length": t, "terminated": term, "seen_shaped": total * scale}})
        env.reset()
    return {ret}
'''


def _learner(tmp_path, monkeypatch, name="my_learner", ret="out", extra_sig=""):
    (tmp_path / f"{name}.py").write_text(LEARNER.format(ret=ret, extra_sig=extra_sig))
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop(name, None)
    return f"algo.train={name}:train"


def _run(tmp_path, *overrides):
    return runner.run(compose([*CARTPOLE, "episodes=3", "env.max_episode_steps=30", *overrides]), tmp_path / "run")


@pytest.mark.parametrize("scheme", ["none", "pbrs", "back"])
def test_the_learner_gets_the_runs_shaped_env_and_its_results_become_the_curve(tmp_path, monkeypatch, scheme):
    train = _learner(tmp_path, monkeypatch)
    summary = _run(tmp_path, train, f"scheme={scheme}")
    curve = pd.read_csv(tmp_path / "run" / files.CURVE)
    assert list(curve.columns) == ["episode", "env_return", "shaped_return", "length", "reached_goal", "seen_shaped"]
    assert summary["episodes"] == 3 and summary["extra_columns"] == ["seen_shaped"]
    # pba-bench's own sum of what its outermost wrapper passed equals what the learner summed
    assert np.allclose(curve["shaped_return"], curve["seen_shaped"], rtol=0, atol=1e-9)
    assert (curve["shaped_return"] != curve["env_return"]).any() == (scheme != "none")
    assert sweep.is_complete(tmp_path / "run", compose([*CARTPOLE, train, f"scheme={scheme}", "episodes=3",
                                                        "env.max_episode_steps=30"]))


def test_the_record_holds_the_sha256_of_the_learners_module(tmp_path, monkeypatch):
    import hashlib

    train = _learner(tmp_path, monkeypatch)
    _run(tmp_path, train)
    digest = hashlib.sha256((tmp_path / "my_learner.py").read_bytes()).hexdigest()
    assert f"    algo.train: {digest}\n" in (tmp_path / "run" / files.CONFIG).read_text()


@pytest.mark.parametrize("ret, message", [
    ("out[:2]", "returned 2 episodes, the run asked for 3"),
    ("{'env_return': 1}", "returned dict: it must return a list of one mapping per episode"),
    ("[{k: v for k, v in o.items() if k != 'length'} for o in out]", "episode 1 lacks length"),
    ("[{**o, 'seen_shaped': float('nan')} for o in out]", "episode 1 has seen_shaped=nan: every value must be a finite"),
    ("[{**o, 'length': o['length'] + 1} for o in out]", "are not the 3 episodes the env ran"),
    ("[o if i else {**o, 'extra': 1.0} for i, o in enumerate(out)]", "episode 2 lacks extra"),
])
def test_a_result_that_breaks_the_contract_is_one_line(tmp_path, monkeypatch, ret, message):
    train = _learner(tmp_path, monkeypatch, ret=ret)
    with pytest.raises(LearnerError, match=message) as err:
        _run(tmp_path, train)
    assert "\n" not in str(err.value) and str(err.value).startswith("algo.train=my_learner:train")
    assert not (tmp_path / "run" / files.SUMMARY).exists()  # nothing that looks complete


@pytest.mark.parametrize("overrides, message", [
    (["algo.train=no_such_module:train"], "algo.train=no_such_module:train cannot be imported"),
    (["+algo.hyperparams.seed=3"], "algo.hyperparams.seed=3 is not allowed: env, seed, episodes, gamma and potential"),
    (["+algo.hyperparams.lr=3"], "algo.train=my_learner:train cannot be called as train(env, *, seed, episodes, gamma, lr)"),
    (["scheme=ahead"], "scheme=ahead is not allowed: none, pbrs or back for algo.train=my_learner:train"),
    (["eval_every=1"], "eval_every=1 is not allowed: 0 for algo=external"),
])
def test_bad_input_is_one_line_before_any_work(tmp_path, monkeypatch, overrides, message):
    train = _learner(tmp_path, monkeypatch)
    with pytest.raises(ConfigError, match="^" + re.escape(message)):
        build.check(compose([*CARTPOLE, train, *overrides]))


def test_look_ahead_goes_to_a_learner_that_declares_a_potential_with_the_unshaped_env(tmp_path, monkeypatch):
    train = _learner(tmp_path, monkeypatch, extra_sig=", potential=None",
                     ret="[{**o, 'phi_at_reset': potential(env.reset(seed=0)[0], {}, 0)} for o in out]")
    summary = _run(tmp_path, train, "scheme=ahead")
    curve = pd.read_csv(tmp_path / "run" / files.CURVE)
    assert summary["status"] == "ok" and (curve["shaped_return"] == curve["env_return"]).all()  # no wrapper
    assert curve["phi_at_reset"].notna().all()  # the learner was handed the potential and could call it
    run = build.make_run(compose([*CARTPOLE, train, "scheme=ahead", "episodes=1"]))
    assert run.scheme.potential.kind == "action"  # what the learner is handed as potential=


def test_the_shipped_reinforce_learns_the_corridor():
    from pba_bench.envs.gym_env import GymConfig
    from pba_bench.trainers import run as run_
    from pba_bench.config import ExternalConfig

    env = GymConfig(id="pba_bench.examples.corridor:Corridor-v0")
    algo = ExternalConfig(train="pba_bench.examples.reinforce:train", hyperparams={"lr": 0.1})
    result = run_.of(env, "none", algo, 0, 300).algo_spec.train(run_.of(env, "none", algo, 0, 300))
    lengths = result.curve["length"]
    assert lengths[-20:].mean() < lengths[:20].mean() / 2  # it walks right much sooner at the end
    assert "policy_norm" in result.curve and result.extra_columns == ("policy_norm",)


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_a_users_learner_runs_a_sweep_from_its_own_folder_resumes_reports_and_names_a_changed_module(tmp_path):
    (tmp_path / "my_learner.py").write_text(LEARNER.format(ret="out", extra_sig=""))
    args = [sys.executable, "-m", "pba_bench.cli", "-m", *CARTPOLE, "algo.train=my_learner:train",
            "scheme=none,pbrs,back", "seed=0-1", "episodes=4", "env.max_episode_steps=40", "name=mine"]
    first = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr
    sweep_dir = tmp_path / "outputs/sweeps/mine"
    assert len(list(sweep_dir.glob("*/summary.json"))) == 6 and (sweep_dir / "convergence_table.md").is_file()
    again = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert "6 of 6 runs already complete, skipped; launching 0" in again.stdout, again.stdout + again.stderr
    report = subprocess.run([sys.executable, "-m", "pba_bench.report.cli", str(sweep_dir)], capture_output=True,
                            text=True, timeout=300)
    assert report.returncode == 0, report.stderr
    (tmp_path / "my_learner.py").write_text(LEARNER.format(ret="out", extra_sig="") + "\n# changed\n")
    changed = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert changed.returncode == 2 and len(changed.stderr.strip().splitlines()) == 1, changed.stderr
    assert "another version of the code it calls (algo.train=my_learner:train" in changed.stderr
    broken = subprocess.run([*args[:-1], "name=broken", "episodes=0"], cwd=tmp_path, capture_output=True, text=True)
    assert broken.returncode == 2 and "episodes=0 is not allowed" in broken.stderr
    assert json.loads(next(sweep_dir.glob("*/summary.json")).read_text())["extra_columns"] == ["seen_shaped"]
