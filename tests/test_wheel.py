"""A wheel install serves everything an editable one does: from a fresh venv holding only the
wheel (built once per session, ``conftest.wheel_venv``), outside the repo, every preset in
``conf/`` composes and validates, every env preset trains an episode with its default learner,
and the console scripts run, ``-m`` sweeps and ``--help`` included."""

import json
import os
import subprocess
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # builds a wheel and a venv, compiles every kernel afresh there

# Extra overrides a preset needs to make a valid run on its own: env=gym has no id and no built-in
# potentials (the README's example ones, which ship in the wheel too), soft-Q serves none/pbrs only,
# DPBA and PIES need an advice reward and a learner that takes them.
NEEDS = {"env=gym": ["env.id=CartPole-v1", "algo=ac_nn",
                     "scheme.action_potential=pba_bench.examples.cartpole:push_under_the_lean"],
         "algo=soft_q": ["scheme=pbrs"], "algo=external": ["algo.train=pba_bench.examples.reinforce:train"],
         # the gridworld has no advice reward built in, and its aliased look-ahead potential no Q0
         "scheme=dpba": ["algo=sarsa", "scheme.advice_reward=pba_bench.examples.advice_grids:grid_good"],
         "scheme=pies": ["algo=sarsa", "scheme.advice_reward=pba_bench.examples.advice_grids:grid_good"],
         "experiment=wiewiora_equivalence": ["env.alias=false"]}
TINY = ["episodes=1", "env.max_episode_steps=20"]

CHECK = r"""
import json, sys
from pathlib import Path

import pba_bench
from hydra import compose, initialize_config_dir

import hydra_plugins.pba_bench_sweeper.pba_sweeper  # noqa: F401  (registers hydra/sweeper=pba)
from pba_bench import build, cli, runner

needs, tiny = json.loads(sys.argv[1]), json.loads(sys.argv[2])
assert Path(pba_bench.__file__).resolve().is_relative_to(Path(sys.prefix).resolve()), pba_bench.__file__
conf = Path(cli.config_dir())
build.register_configs()
done = {"composed": [], "trained": {}}
with initialize_config_dir(config_dir=str(conf), version_base="1.3"):
    for group, (choices, _) in cli.config_groups(conf).items():
        for choice in choices:
            overrides = [f"{group}={choice}", *needs.get(f"{group}={choice}", [])]
            cfg = compose("config", overrides=overrides, return_hydra_config=group.startswith("hydra/"))
            if not group.startswith("hydra/"):
                build.check(cfg)
            done["composed"].append(f"{group}={choice}")
    for choice, envs in cli.per_env_files(conf).items():  # setting=authors_code: one file per env
        group = choice.split("=")[0]
        for env in envs:
            build.check(compose("config", overrides=[choice, f"env={env}"]))
            done["composed"].append(f"{group}/{choice.split('=')[1]}={env}")
    for env in cli.config_groups(conf)["env"][0]:
        cfg = compose("config", overrides=[f"env={env}", *tiny, *needs.get(f"env={env}", [])])
        summary = runner.run(cfg, Path("runs") / env)
        done["trained"][env] = [cfg.algo.name, summary["episodes"]]
print(json.dumps(done))
"""


def _run(venv: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    return subprocess.run(list(args), cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def test_every_preset_composes_and_every_env_trains_from_the_wheel(wheel_venv, tmp_path):
    proc = _run(wheel_venv, tmp_path, str(wheel_venv / "bin/python"), "-c", CHECK, json.dumps(NEEDS), json.dumps(TINY))
    assert proc.returncode == 0, proc.stderr
    done = json.loads(proc.stdout.strip().splitlines()[-1])
    conf = Path(__file__).resolve().parents[1] / "conf"
    presets = {f"{p.parent.relative_to(conf).as_posix()}={p.stem}" for p in conf.rglob("*/*.yaml")}
    assert presets <= set(done["composed"])  # the wheel carries every preset of the repo
    assert done["trained"] == {  # each env preset's own default learner (env=gym has none: algo= given)
        "acrobot": ["ac_nn", 1], "cartpole": ["ac_nn", 1], "frozen_lake_8x8": ["ac_tabular", 1], "gym": ["ac_nn", 1],
        "mountain_car": ["ac_nn", 1], "mountain_car_v0": ["ac_nn", 1], "puddle_jump": ["ac_tabular", 1],
        "advice_toy": ["sarsa", 1], "advice_grid": ["sarsa", 1]}


def test_the_console_scripts_run_from_the_wheel(wheel_venv, tmp_path):
    bin_ = wheel_venv / "bin"  # the wheel's own console scripts, never another install's on PATH
    solo = _run(wheel_venv, tmp_path, str(bin_ / "pba-bench"), "env=cartpole", *TINY, "hydra.run.dir=cp")
    assert solo.returncode == 0, solo.stderr
    assert "gym back ac_nn seed=0" in solo.stdout and (tmp_path / "cp/summary.json").is_file()
    sweep = _run(wheel_venv, tmp_path, str(bin_ / "pba-bench"), "-m", "scheme=none,back", "episodes=2", "name=w")
    assert sweep.returncode == 0, sweep.stderr
    assert (tmp_path / "outputs/sweeps/w/convergence_table.md").is_file()
    report = _run(wheel_venv, tmp_path, str(bin_ / "pba-bench-report"), "outputs/sweeps/w")
    assert report.returncode == 0, report.stderr
    played = _run(wheel_venv, tmp_path, str(bin_ / "pba-bench-eval"), "outputs/sweeps/w", "--episodes", "2",
                  "--policy-map")  # the gridworld's saved policies, played and mapped
    assert played.returncode == 0, played.stderr
    assert played.stdout.count("2 episodes: return") == 2
    assert len(list(tmp_path.glob("outputs/sweeps/w/*/policy_map.png"))) == 2
    helped = _run(wheel_venv, tmp_path, str(bin_ / "pba-bench"), "--help")
    assert helped.returncode == 0 and helped.stdout.startswith("usage: pba-bench"), helped.stderr


def test_importing_the_package_registers_its_gymnasium_env(wheel_venv, tmp_path):
    code = ("import gymnasium, pba_bench; env = gymnasium.make('pba_bench/PuddleJump-v0'); "
            "print(env.reset(seed=0)[1]['state'], env.spec.max_episode_steps)")
    proc = _run(wheel_venv, tmp_path, str(wheel_venv / "bin/python"), "-c", code)
    assert proc.returncode == 0 and proc.stdout.split() == ["(0,", "0)", "500"], proc.stderr
