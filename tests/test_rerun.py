"""pba-bench-rerun: a stored run retrains to the same curve.csv, bit for bit; a changed one is caught."""

import gzip
import subprocess
import sys

import pytest


@pytest.mark.slow  # end to end through subprocesses (pytest -m slow; .ci/run runs it)
def test_rerun_matches_and_detects_a_changed_curve(tmp_path):
    subprocess.run([sys.executable, "-m", "pba_bench.cli", "episodes=15", "hydra.run.dir=run"], cwd=tmp_path,
                   check=True, capture_output=True)
    run = tmp_path / "run"
    rerun = [sys.executable, "-m", "pba_bench.rerun", str(run)]
    ok = subprocess.run(rerun, capture_output=True, text=True)
    assert ok.returncode == 0 and "matches bit for bit" in ok.stdout
    curve = (run / "curve.csv").read_bytes()
    (run / "curve.csv").unlink()
    (run / "curve.csv.gz").write_bytes(gzip.compress(curve, mtime=0))
    assert subprocess.run(rerun, capture_output=True, text=True).returncode == 0
    (run / "curve.csv.gz").write_bytes(gzip.compress(curve.replace(b"False", b"True", 1), mtime=0))
    bad = subprocess.run(rerun, capture_output=True, text=True)
    assert bad.returncode == 1 and "DIFFERS" in bad.stdout


@pytest.mark.slow  # end to end through subprocesses (pytest -m slow; .ci/run runs it)
def test_configs_recorded_before_configurable_potentials_still_rerun_and_resume(tmp_path):
    from omegaconf import OmegaConf

    from pba_bench import sweep
    from pba_bench.build import upgrade_recorded

    subprocess.run([sys.executable, "-m", "pba_bench.cli", "episodes=15", "hydra.run.dir=run"], cwd=tmp_path,
                   check=True, capture_output=True)
    run, legacy = tmp_path / "run", tmp_path / "legacy"
    legacy.mkdir()
    cfg = OmegaConf.load(run / "config.yaml")
    old = OmegaConf.to_container(cfg)  # the form written up to commit f1ca013: no record block either
    del old["record"]
    del old["scheme"]["potential"], old["scheme"]["potential_kwargs"]
    old["env"].update(u0=0.0, u1=0.1, advice_high=0.15)
    OmegaConf.save(OmegaConf.create(old), legacy / "config.yaml")
    for name in ("curve.csv", "summary.json"):
        (legacy / name).write_bytes((run / name).read_bytes())
    del cfg["record"]
    assert sweep.result_config(upgrade_recorded(OmegaConf.create(old))) == sweep.result_config(cfg)
    assert sweep.is_complete(legacy, cfg)  # a resumed sweep skips it rather than calling it a mismatch
    ok = subprocess.run([sys.executable, "-m", "pba_bench.rerun", str(legacy)], capture_output=True, text=True)
    assert ok.returncode == 0 and "matches bit for bit" in ok.stdout, ok.stdout


def _with_recorded_cpu(config_yaml, cpu):
    """Rewrite a run record's ``cpu`` (outside the checksummed body, as a run made elsewhere has it)."""
    text = config_yaml.read_text()
    line = next(ln for ln in text.splitlines() if ln.startswith("  cpu: "))
    config_yaml.write_text(text.replace(line, f"  cpu: {cpu}", 1))


def test_an_sb3_run_is_compared_bit_for_bit_on_its_own_cpu_and_checked_for_its_shape_elsewhere(tmp_path):
    pytest.importorskip("stable_baselines3")
    from composing import compose

    from pba_bench import machine, rerun, runner

    run = tmp_path / "run"
    runner.run(compose(["algo=sb3_a2c", "episodes=3", "env.max_episode_steps=40"]), run)
    assert f"  cpu: {machine.cpu_model()}\n" in (run / "config.yaml").read_text()
    match, message = rerun.rerun(run)
    assert match and "matches bit for bit" in message, message
    _with_recorded_cpu(run / "config.yaml", "Another CPU 9000")
    match, message = rerun.rerun(run, episodes=2)
    assert match and "not compared bit for bit: made on Another CPU 9000" in message, message
    assert "retrains 2 episodes with the stored columns" in message
    curve = (run / "curve.csv").read_text().splitlines()
    (run / "curve.csv").write_text("\n".join([curve[0].replace(",length", ",steps"), *curve[1:]]) + "\n")
    match, message = rerun.rerun(run)
    assert not match and "DIFFERS in its columns or episodes" in message


def test_a_run_recorded_without_its_cpu_takes_it_from_its_studys_manifest(tmp_path):
    from pba_bench import machine, rerun

    study = tmp_path / "study"
    (study / "run").mkdir(parents=True)
    (study / "MANIFEST").write_text("command: x\nmachine: x86_64, Intel(R) Xeon(R) Processor, 2 cores, 24 GiB\n")
    assert rerun.made_on(study / "run", {}) == "Intel(R) Xeon(R) Processor"
    assert rerun.made_on(study / "run", {"cpu": "AMD EPYC"}) == "AMD EPYC"
    assert machine.manifest_cpu(tmp_path) is None


def test_summaries_of_exact_analyses_agree_within_the_stated_tolerance():
    from pba_bench import build, rerun

    stored = {"j": 998.9500000000011, "deterministic": True, "policy": [0.5, 1.0], "n": 3}
    assert rerun.agree({**stored, "j": 998.9500000000008}, stored, build.EXACT_RTOL, build.EXACT_ATOL)
    assert not rerun.agree({**stored, "j": 998.9500000000008}, stored)  # bytes: no tolerance
    assert not rerun.agree({**stored, "j": 998.951}, stored, build.EXACT_RTOL, build.EXACT_ATOL)
    assert not rerun.agree({**stored, "policy": [0.5, 1.0, 0.0]}, stored, build.EXACT_RTOL)
    assert not rerun.agree({**stored, "deterministic": 1}, stored, build.EXACT_RTOL)
    assert not rerun.agree({**stored, "n": 3.0000001}, stored, build.EXACT_RTOL)


def test_a_learner_whose_first_episodes_depend_on_its_budget_is_rerun_whole_only():
    from pathlib import Path

    from pba_bench import packed, rerun
    from pba_bench.trainers import registry as algos

    assert [n for n, s in algos.ALGOS.items() if not s.prefix_reruns] == ["sb3_dqn"]  # its epsilon spans the budget
    study = Path(__file__).resolve().parents[1] / "outputs/suite/acrobot/sb3_dqn"  # packed (runs.zip)
    run_dir = study / next(name for name in packed.subfolders(study) if name.endswith("seed=1"))
    match, message = rerun.rerun(run_dir, episodes=3)  # refused before any training
    assert not match and "--episodes=3 is not allowed for algo=sb3_dqn" in message and "rerun it whole" in message
