"""Sweeps end to end: every report file, resume after a real SIGKILL, identity, launchers."""

import json
import os
import re
import signal
import subprocess
import sys
import time

import pytest
from omegaconf import OmegaConf

CLI = [sys.executable, "-m", "pba_bench.cli"]


def sweep(tmp_path, *args, check=True):
    proc = subprocess.run([*CLI, "-m", *args], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def runs_of(tmp_path, name):
    return sorted(p.parent for p in (tmp_path / "outputs/sweeps" / name).glob("*/summary.json"))


def summary_without_timing(run):
    s = json.loads((run / "summary.json").read_text())
    s.pop("timing")
    return s


def test_tiny_sweep_writes_every_report_file(tmp_path):
    proc = sweep(tmp_path, "scheme=none,back", "env.p_jump=0.2,0.5", "seed=0-1", "episodes=5",
                 "env.max_episode_steps=50", "name=tiny")
    out = tmp_path / "outputs/sweeps/tiny"
    for name in ("runs.csv", "convergence_table.md", "convergence_table.csv", "curves.png", "curves.csv",
                 "comparisons.md", "comparisons.csv", "p_jump.png", "p_jump.csv"):
        assert (out / name).is_file(), name
    assert (out / "env.max_episode_steps=50,env.p_jump=0.5,episodes=5,scheme=back,seed=1/curve.csv").is_file()
    last = proc.stdout.strip().splitlines()[-1]
    assert last.startswith("pba-bench: report of 8 runs:") and "convergence_table.md" in last and "curves.png" in last


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_resume_after_sigkill_trains_exactly_the_missing_runs(tmp_path):
    args = ["scheme=none,back", "seed=0-5", "episodes=3000"]
    victim = subprocess.Popen([*CLI, "-m", *args, "name=r"], cwd=tmp_path, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 120
    while len(runs_of(tmp_path, "r")) < 3 and time.time() < deadline and victim.poll() is None:
        time.sleep(0.02)
    os.killpg(victim.pid, signal.SIGKILL)
    victim.wait()
    done_before = len(runs_of(tmp_path, "r"))
    assert 3 <= done_before < 12, "the kill should land part-way"

    resumed = sweep(tmp_path, *args, "name=r")
    assert f"{done_before} of 12 runs already complete, skipped; launching {12 - done_before}" in resumed.stdout
    assert len(re.findall(r"^\[\d+/\d+\] ", resumed.stdout, flags=re.M)) == 12 - done_before

    sweep(tmp_path, *args, "name=u")  # uninterrupted reference
    resumed_runs, clean_runs = runs_of(tmp_path, "r"), runs_of(tmp_path, "u")
    assert [r.name for r in resumed_runs] == [r.name for r in clean_runs] and len(clean_runs) == 12
    for a, b in zip(resumed_runs, clean_runs):
        assert (a / "curve.csv").read_bytes() == (b / "curve.csv").read_bytes(), a.name
        assert summary_without_timing(a) == summary_without_timing(b)
        assert not list(a.glob(".*.tmp"))
    assert len((tmp_path / "outputs/sweeps/r/runs.csv").read_text().splitlines()) == 13


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_mismatched_stored_run_stops_the_sweep_and_resume_false_retrains(tmp_path):
    base = ["seed=0-1", "env.max_episode_steps=50", "hydra.sweep.subdir=s${seed}", "name=m"]
    sweep(tmp_path, *base, "episodes=5")
    bad = sweep(tmp_path, *base, "episodes=6", check=False)
    assert bad.returncode != 0
    line = bad.stderr.strip().splitlines()[-1]
    assert "episodes: 5 -> 6" in line and "name=" in line and "resume=false" in line
    again = sweep(tmp_path, *base, "episodes=6", "resume=false")
    assert len(re.findall(r"^\[\d+/2\] ", again.stdout, flags=re.M)) == 2
    assert json.loads((tmp_path / "outputs/sweeps/m/s0/summary.json").read_text())["episodes"] == 6


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_joblib_launcher_gives_the_same_runs_as_the_basic_one(tmp_path):
    args = ["scheme=none,back", "seed=0-1", "episodes=40"]
    sweep(tmp_path, *args, "hydra/launcher=parallel", "name=par")
    sweep(tmp_path, *args, "name=seq")
    par, seq = runs_of(tmp_path, "par"), runs_of(tmp_path, "seq")
    assert len(par) == 4 and [p.name for p in par] == [s.name for s in seq]
    for a, b in zip(par, seq):
        assert (a / "curve.csv").read_bytes() == (b / "curve.csv").read_bytes()
    assert (tmp_path / "outputs/sweeps/par/convergence_table.md").is_file()


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_submitit_local_launcher(tmp_path):
    sweep(tmp_path, "hydra/launcher=submitit_local", "scheme=none,back", "seed=0", "episodes=5", "name=sub")
    assert len(runs_of(tmp_path, "sub")) == 2
    assert (tmp_path / "outputs/sweeps/sub/convergence_table.md").is_file()


def test_slurm_launcher_config_composes(tmp_path):
    proc = subprocess.run([*CLI, "hydra/launcher=slurm", "--cfg", "hydra"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "SlurmLauncher" in proc.stdout and "cpus_per_task: 1" in proc.stdout


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_mountain_car_sweep_is_packed_and_a_packed_run_equals_a_solo_run(tmp_path):
    tiny = ["env=mountain_car", "algo=ac_nn", "episodes=2", "env.max_episode_steps=30"]
    proc = sweep(tmp_path, *tiny, "scheme=none,back", "seed=0,1", "name=mc")
    assert "Launching 1 jobs" in proc.stdout + proc.stderr
    assert not list((tmp_path / "outputs/sweeps/mc").glob(".batches/*"))  # a sweep removes its own job specs
    assert len(re.findall(r"^\[\d/4\] ", proc.stdout, flags=re.M)) == 4
    packed = tmp_path / "outputs/sweeps/mc/algo=ac_nn,env.max_episode_steps=30,env=mountain_car,episodes=2,scheme=back,seed=1"
    assert (packed / ".hydra/overrides.yaml").is_file()
    subprocess.run([*CLI, *tiny, "scheme=back", "seed=1", "hydra.run.dir=solo"], cwd=tmp_path, check=True,
                   capture_output=True)
    assert (packed / "curve.csv").read_bytes() == (tmp_path / "solo/curve.csv").read_bytes()
    unpacked = sweep(tmp_path, *tiny, "scheme=none,back", "seed=0,1", "batch_size=1", "name=mc1")
    assert "Launching 4 jobs" in unpacked.stdout + unpacked.stderr


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_every_stored_run_has_the_config_a_solo_run_composes(tmp_path):
    # The sweeper composes one job per choice of config groups with Hydra and derives the others;
    # each stored config.yaml must be exactly what `pba-bench <that run's overrides>` composes.
    from composing import compose

    from pba_bench import build

    # env.state_potential is read by scheme.state_potential's interpolation: a derived job must re-resolve it
    pbrs = "pba_bench.paper_potentials:puddle_jump_pbrs,pba_bench.paper_potentials:puddle_jump_authors_pbrs"
    sweep(tmp_path, "env.p_jump=0.1,0.5", "scheme=none,pbrs", "seed=0,1", "algo.lr_actor=0.1,0.2", "episodes=3",
          "env.max_episode_steps=40", f"env.state_potential={pbrs}", "+scheme.potential_kwargs.u1=0.3", "name=derived")
    run_dirs = [p.parent for p in (tmp_path / "outputs/sweeps/derived").glob("*/summary.json")]
    assert len(run_dirs) == 32
    for run_dir in run_dirs:
        overrides = OmegaConf.to_container(OmegaConf.load(run_dir / ".hydra/overrides.yaml"))
        assert (run_dir / "config.yaml").read_text() == build.record_text(compose(overrides)), run_dir.name


def test_a_group_smaller_than_the_batch_size_is_split_over_the_parallel_workers(tmp_path):
    # A resumed sweep whose few missing runs fit one batch, or batch_size=60 over 3 runs, would put
    # every run on one core; with two workers the group is split in two (each still <= batch_size).
    from composing import compose

    from pba_bench import sweeper

    runs = [compose(["env=mountain_car", "algo=ac_nn", f"scheme={s}", "seed=0", "batch_size=60"])
            for s in ("none", "ahead", "back")]
    pending = [([f"scheme={c.scheme.name}"], c, tmp_path / c.scheme.name) for c in runs]

    def sizes(workers):
        jobs = sweeper.pack(pending, tmp_path / f"specs{workers}", workers)
        return sorted(len(json.loads((tmp_path / f"specs{workers}" / f"{sweeper.spec_name('0' * 16, i)}.json")
                                     .read_text())["members"]) for i in range(len(jobs)))

    assert sizes(1) == [3]
    assert sizes(2) == [1, 2]
    assert sizes(8) == [1, 1, 1]  # never an empty job
    joblib = OmegaConf.create({"_target_": "hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher",
                               "n_jobs": -1})
    assert sweeper.local_workers(joblib) == os.cpu_count()
    assert sweeper.local_workers(OmegaConf.merge(joblib, {"n_jobs": 3})) == 3
    assert sweeper.local_workers(OmegaConf.create({"submitit_folder": "x", "timeout_min": 60})) == 1
