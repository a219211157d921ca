"""Run records: versioned config.yaml, legacy and later keys read at their defaults, committed
results that still resume as complete and rerun bit for bit, and batches that check their members."""

import dataclasses
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from composing import compose
from pba_bench import __version__, build, packed, runner, sweep
from pba_bench.trainers import registry as algos
from pba_bench.errors import BatchMismatchError, SweepMismatchError

ROOT = Path(__file__).resolve().parents[1]
OUTPUTS = ROOT / "outputs"
CLI = [sys.executable, "-m", "pba_bench.cli"]


def run_cli(cwd, *args, check=True):
    proc = subprocess.run([*CLI, *args], cwd=cwd, capture_output=True, text=True, timeout=600)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_config_yaml_records_the_numerics_and_package_versions(tmp_path):
    run_cli(tmp_path, "episodes=3", "hydra.run.dir=run")
    stored = OmegaConf.load(tmp_path / "run/config.yaml")
    assert stored.record.numerics_version == algos.spec("ac_tabular").numerics_version
    assert stored.record.package_version == __version__
    cfg, record = build.read_recorded(tmp_path / "run/config.yaml")
    assert "record" not in cfg and record["numerics_version"] == algos.spec("ac_tabular").numerics_version


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_a_run_of_another_numerics_version_is_not_the_same_run(tmp_path, monkeypatch):
    args = ["-m", "scheme=none,back", "episodes=3", "name=v"]
    run_cli(tmp_path, *args)
    run_dir = next((tmp_path / "outputs/sweeps/v").glob("*scheme=back*"))
    cfg, _ = build.read_recorded(run_dir / "config.yaml")
    assert sweep.is_complete(run_dir, cfg)
    monkeypatch.setitem(algos.ALGOS, "ac_tabular", dataclasses.replace(algos.spec("ac_tabular"), numerics_version=2))
    with pytest.raises(SweepMismatchError, match="numerics version 1 .* version 2"):
        sweep.is_complete(run_dir, cfg)
    monkeypatch.undo()
    # Through the CLI: a stored record of version 0 stops the sweep with one line naming it.
    text = (run_dir / "config.yaml").read_text().replace("numerics_version: 1", "numerics_version: 0")
    (run_dir / "config.yaml").write_text(text)
    proc = run_cli(tmp_path, *args, check=False)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "numerics version 0" in proc.stderr and "resume=false" in proc.stderr


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_a_key_added_later_with_a_default_keeps_old_sweeps_complete(tmp_path):
    """A record written before a key existed lacks it: it reads at its schema default, the sweep
    resumes as complete and the run reruns bit for bit."""
    args = ["-m", "scheme=none,ahead", "seed=0-1", "episodes=5", "name=old"]
    run_cli(tmp_path, *args)
    runs = sorted((tmp_path / "outputs/sweeps/old").glob("*/config.yaml"))
    assert len(runs) == 4
    for path in runs:  # as if written before these keys existed (and before run records had versions)
        data = OmegaConf.to_container(OmegaConf.load(path))
        del data["env"]["converge_fraction"], data["scheme"]["terminal_potential"], data["batch_size"]
        del data["record"]
        OmegaConf.save(OmegaConf.create(data), path)
    resumed = run_cli(tmp_path, *args)
    assert "4 of 4 runs already complete, skipped; launching 0" in resumed.stdout
    rerun = subprocess.run([sys.executable, "-m", "pba_bench.rerun", str(runs[0].parent)], capture_output=True,
                           text=True)
    assert rerun.returncode == 0 and "matches bit for bit" in rerun.stdout, rerun.stdout


# A sample of committed runs of every trainer and experiment: (run folder, episodes to rerun or
# None for the whole run). Neural and SB3 runs rerun their first episodes (minutes otherwise).
COMMITTED = [
    ("paper/gridworld_p0.2/env.alias=False,scheme=ahead,seed=0", None),
    ("paper/gridworld_p0.2/env.alias=True,scheme=back,seed=7", None),
    ("lr_sensitivity/gridworld/algo.lr_actor=0.05,env.alias=True,scheme=pbrs,seed=4", None),
    ("paper/gridworld_pjump/env.p_jump=0.1,scheme=pbrs,seed=3", None),  # curve pruned: the summary is compared
    ("lr_sensitivity/gridworld/algo.lr_actor=0.002,env.alias=False,scheme=none,seed=1", None),
    ("paper/mountain_car/algo=ac_nn,env=mountain_car,scheme=back,seed=0", 2),
    ("paper/mountain_car/algo=ac_nn,env=mountain_car,scheme=ahead,seed=8", 2),
    ("paper/mountain_car_cost1/algo=ac_nn,env.action_cost=1.0,env=mountain_car,scheme=pbrs,seed=1", 2),
    ("lr_sensitivity/mountain_car/algo.lr_actor=0.0001,algo=ac_nn,env=mountain_car,scheme=none,seed=0", 2),
    ("sb3_mountain_car/algo=sb3_a2c,env=mountain_car,scheme=back,seed=1", 3),
    ("paper/soft_q_equivalence", None),
    ("paper/soft_q_equivalence_terminal1", None),
    ("paper/exact_p0.2", None),
    ("authors_code/ablation/authors_code/back_seed7", None),  # setting=authors_code: every option at once
    ("authors_code/ablation/paper_text+learning_rates/ahead_seed3", None),  # curve pruned
    ("authors_code/pjump_authors_code/env.p_jump=0.5,scheme=pbrs,seed=2,setting=authors_code", None),
    ("authors_code/printout/back_seed42", None),
    # the mountain-car anchor: every notebook option at once (the 400-wide critic), and one switched alone
    ("authors_code/mountain_car/printout/back_seed3", 2),
    ("authors_code/mountain_car/table1/ahead_seed1", 2),
    ("authors_code/mountain_car/ablation/paper_text+adam/none_seed4", 2),
    ("authors_code/mountain_car/ablation/paper_text+init/pbrs_seed3", 2),  # ablation (a)'s PBRS cells
    ("authors_code/mountain_car/ablation/authors_code-architecture/back_seed2", 2),  # ablation (b)
    # the suite: a whole tabular run (its eval.csv compared too), an ac_nn one's first episodes
    ("suite/frozen_lake_8x8/ac_tabular/algo.lr_actor=0.5,algo.lr_critic=0.01,algo=ac_tabular,env=frozen_lake_8x8,"
     "eval_episodes=100,eval_every=300,scheme=back,seed=3", None),
    # float32 on discrete actions: 50 episodes pass episode 48, where a softmax sum rounded otherwise
    # first parts from the stored curve (as on Acrobot at episode 3)
    ("suite/cartpole/ac_nn/algo.lr_actor=0.0003,algo.lr_critic=0.001,algo=ac_nn,env=cartpole,eval_episodes=10,"
     "eval_every=40,scheme=back,seed=0", 50),
    ("suite/tuning/acrobot_ac_nn/algo.lr_actor=0.001,algo.lr_critic=0.001,algo=ac_nn,env=acrobot,scheme=none,seed=101", 4),
    # DQN whole: its epsilon schedule spans a fraction of the budget, so a shorter rerun is another run
    ("suite/acrobot/sb3_dqn/algo=sb3_dqn,env=acrobot,eval_episodes=10,eval_every=20,scheme=back,seed=1", None),
    # the advice experiments (packed): DPBA uncorrected with bad advice on the toy, PIES on the 20x20 grid
    ("advice/toy/dpba_bad/algo.epsilon=0.1,algo.epsilon_final=0,algo.gamma=0.3,algo.lr=0.05,algo=sarsa,"
     "env=advice_toy,scheme.acts_on=q,scheme.advice_lr=0.2,scheme.advice_reward=pba_bench.examples.advice_grids\\:"
     "toy_bad,scheme=dpba,seed=7", None),
    ("advice/grid/pies_bad/algo.epsilon=0.1,algo.epsilon_final=0.1,algo.gamma=0.99,algo.lr=0.05,algo=sarsa,"
     "env=advice_grid,scheme.advice_lr=0.5,scheme.advice_reward=pba_bench.examples.advice_grids\\:grid_bad,"
     "scheme.xi_episodes=100,scheme=pies,seed=3", None),
]


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
@pytest.mark.parametrize("run, episodes", COMMITTED, ids=[r for r, _ in COMMITTED])
def test_committed_runs_still_resume_as_complete_and_rerun_bit_for_bit(run, episodes):
    run_dir = OUTPUTS / run
    with packed.readable(run_dir) as folder:  # big studies are committed packed (runs.zip)
        assert (folder / "summary.json").is_file(), f"{run} is not committed any more: update the sample"
        overrides = OmegaConf.to_container(OmegaConf.load(folder / ".hydra/overrides.yaml"))
        assert sweep.is_complete(folder, compose(overrides))
    extra = [] if episodes is None else ["--episodes", str(episodes)]
    proc = subprocess.run([sys.executable, "-m", "pba_bench.rerun", str(run_dir), *extra], capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0 and (" bit for bit" in proc.stdout or "summary.json matches" in proc.stdout), \
        proc.stdout + proc.stderr


def test_runs_whose_curves_were_pruned_are_complete_and_reported_without_a_note(tmp_path):
    sweep_dir = OUTPUTS / "paper/gridworld_pjump"  # the p_j sweep keeps summaries only
    runs = ["env.p_jump=0.1,scheme=pbrs,seed=3", "env.p_jump=1.0,scheme=back,seed=49"]
    for run in runs:
        packed.copy(sweep_dir / run, tmp_path / "runs" / run)
        overrides = OmegaConf.to_container(OmegaConf.load(tmp_path / "runs" / run / ".hydra/overrides.yaml"))
        assert (tmp_path / "runs" / run / "curve.pruned").is_file()
        assert sweep.is_complete(tmp_path / "runs" / run, compose(overrides))
    proc = subprocess.run([sys.executable, "-m", "pba_bench.report.cli", str(tmp_path / "runs")], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0 and "note" not in proc.stderr, proc.stderr
    (tmp_path / "runs" / runs[1] / "curve.pruned").unlink()  # without its marker a missing curve is damage
    assert sweep.incomplete_reason(tmp_path / "runs" / runs[1], compose(overrides)) == "curve.csv missing"


def test_rerun_of_an_experiment_detects_a_changed_summary(tmp_path):
    shutil.copytree(OUTPUTS / "paper/exact_p0.2", tmp_path / "exact")
    summary = json.loads((tmp_path / "exact/summary.json").read_text())
    summary["j_star_mdp"] += 1e-5  # beyond the stated tolerance (1e-9 relative)
    (tmp_path / "exact/summary.json").write_text(json.dumps(summary))
    proc = subprocess.run([sys.executable, "-m", "pba_bench.rerun", str(tmp_path / "exact")], capture_output=True,
                          text=True)
    assert proc.returncode == 1 and "summary.json DIFFERS" in proc.stdout


def _members(tmp_path, *variants):
    """Packed-job members (config, run dir, overrides): mountain car ac_nn, one per override list."""
    base = ["env=mountain_car", "algo=ac_nn", "episodes=1", "env.max_episode_steps=5"]
    out = []
    for i, extra in enumerate(variants):
        cfg = compose(base + list(extra))
        out.append((OmegaConf.create(OmegaConf.to_container(cfg, resolve=True)), tmp_path / f"m{i}", []))
    return out


@pytest.mark.parametrize("other, key", [
    (["env.action_cost=1.0"], "env.action_cost"),
    (["episodes=2"], "episodes"),
    (["env.max_episode_steps=6"], "env.max_episode_steps"),
    (["algo.hidden=[32,32]"], "algo.hidden"),
    (["algo.dtype=float64"], "algo.dtype"),
    (["algo.gamma=0.9"], "algo.gamma"),
])
def test_a_batch_whose_members_disagree_on_a_shared_key_is_refused(tmp_path, other, key):
    members = _members(tmp_path, ["seed=0"], ["seed=1", *other])
    with pytest.raises(BatchMismatchError, match=rf"^{key}: members of one lockstep batch must agree"):
        runner.run_batch(members)
    assert not any(d.exists() for _, d, _ in members)  # refused before any work


def test_a_batch_may_mix_seeds_schemes_and_learning_rates(tmp_path, monkeypatch):
    (tmp_path / "speed_potential.py").write_text("def speed(obs, info):\n    return 10.0 * abs(float(obs[1]))\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    members = _members(tmp_path, ["seed=0", "scheme=none"], ["seed=1", "scheme=back", "algo.lr_actor=1e-3"],
                       ["seed=2", "scheme=pbrs", "scheme.state_potential=pba_bench.paper_potentials:mountain_car_pbrs"],
                       ["seed=3", "scheme=pbrs", "scheme.state_potential=speed_potential:speed"])
    summaries = runner.run_batch(members)
    assert [s["status"] for s in summaries] == ["ok", "ok", "ok", "ok"]


def test_the_batched_trainer_itself_refuses_members_of_different_networks():
    from pba_bench.config import AcNNConfig
    from pba_bench.envs.mountain_car import MountainCarConfig
    from pba_bench.trainers import ac_nn

    env = MountainCarConfig(max_episode_steps=5)
    for key, value in (("hidden", (32,)), ("dtype", "float64")):
        other = AcNNConfig(**{key: value})
        members = [ac_nn.Member("none", AcNNConfig(), 0), ac_nn.Member("none", other, 1)]
        with pytest.raises(BatchMismatchError, match=f"algo.{key}"):
            ac_nn.train_batch(env, members, 1)


def test_a_damaged_record_block_is_named_not_trusted(tmp_path):
    from pba_bench.errors import DamagedRunError

    run_cli(tmp_path, "episodes=3", "hydra.run.dir=run")
    path = tmp_path / "run/config.yaml"
    text = path.read_text()
    path.write_text(text.replace("  numerics_version: 1\n", ""))
    with pytest.raises(DamagedRunError, match="incomplete record block \\(lacks numerics_version\\)"):
        build.read_recorded(path)
    path.write_text(text.replace("p_jump: 0.2", "p_jump: 0.3"))
    with pytest.raises(DamagedRunError, match="does not match its record's checksum"):
        build.read_recorded(path)
