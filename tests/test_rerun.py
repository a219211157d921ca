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
