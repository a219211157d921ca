"""pba-bench-rerun: a stored run retrains to the same curve.csv, bit for bit; a changed one is caught."""

import gzip
import subprocess
import sys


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
