"""The Slurm path on a real (one-node) Slurm: `bash scripts/local_slurm.sh start` brings one up, and
`.ci/run` does so before the tests. Sweeps through hydra/launcher=slurm give the basic launcher's
bytes, resume after scancel, and report failed and killed jobs in one line each."""

import getpass
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest


def _cluster_up() -> str | None:
    if shutil.which("sbatch") is None:
        return "no sbatch on PATH: start a local cluster with `bash scripts/local_slurm.sh start`"
    proc = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    if proc.returncode != 0 or not proc.stdout.strip():
        return f"sinfo finds no Slurm cluster ({proc.stderr.strip()[:80]}): `bash scripts/local_slurm.sh start`"
    return None


REASON = _cluster_up()
pytestmark = [pytest.mark.slurm, pytest.mark.slow, pytest.mark.skipif(REASON is not None, reason=REASON or "")]
CLI = [sys.executable, "-m", "pba_bench.cli", "-m"]
SLURM = ["hydra/launcher=slurm", "hydra.launcher.timeout_min=10"]


def sweep(cwd, *args, check=True, env=None):
    proc = subprocess.run([*CLI, *args], cwd=cwd, capture_output=True, text=True, timeout=600, env=env)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def curves(sweep_dir: Path) -> dict[str, bytes]:
    return {p.parent.name: p.read_bytes() for p in sorted(sweep_dir.glob("*/curve.csv"))}


@pytest.mark.parametrize("args", [
    ["scheme=none,back", "seed=0-1", "episodes=20"],  # gridworld: one packed job of 4 runs
    ["env=mountain_car", "algo=ac_nn", "scheme=none,ahead", "seed=0-1", "episodes=2",  # one lockstep job
     "env.max_episode_steps=50"],
], ids=["gridworld", "mountain_car"])
def test_a_slurm_sweep_gives_the_basic_launchers_bytes(tmp_path, args):
    out = sweep(tmp_path, *SLURM, *args, "hydra.sweep.dir=slurm")
    assert "Bypassing sacct error" not in out.stdout + out.stderr
    sweep(tmp_path, *args, "hydra.sweep.dir=basic")
    got, want = curves(tmp_path / "slurm"), curves(tmp_path / "basic")
    assert len(got) == 4 and got == want
    assert (tmp_path / "slurm/convergence_table.md").is_file()


def test_a_sweep_cancelled_with_scancel_resumes_with_exactly_the_missing_runs(tmp_path):
    args = ["scheme=back", "seed=0-5", "episodes=1500", "batch_size=1"]
    one_at_a_time = [*SLURM, "hydra.launcher.array_parallelism=1"]
    victim = subprocess.Popen([*CLI, *one_at_a_time, *args, "hydra.sweep.dir=s"], cwd=tmp_path, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while len(list((tmp_path / "s").glob("*/summary.json"))) < 2 and time.time() < deadline:
        time.sleep(0.2)
    subprocess.run(["scancel", f"--user={getpass.getuser()}"], check=True)  # every job of this sweep
    _, err = victim.communicate(timeout=300)
    done = len(list((tmp_path / "s").glob("*/summary.json")))
    assert victim.returncode == 2 and 2 <= done < 6, (victim.returncode, done, err)
    assert "CANCELLED" in err and "Traceback" not in err
    resumed = sweep(tmp_path, *one_at_a_time, *args, "hydra.sweep.dir=s")
    assert f"{done} of 6 runs already complete, skipped; launching {6 - done}" in resumed.stdout
    sweep(tmp_path, *args, "hydra.sweep.dir=ref")
    assert curves(tmp_path / "s") == curves(tmp_path / "ref") and len(curves(tmp_path / "ref")) == 6


FAILING_POTENTIAL = '''
calls = 0

def phi(obs, info):
    """A state potential that works where pba-bench probes it, then fails inside the training job."""
    global calls
    calls += 1
    if calls > 50:
        raise RuntimeError("the potential broke")
    return 0.0
'''


def test_a_failing_job_is_one_line_and_the_other_jobs_results_are_kept(tmp_path):
    (tmp_path / "flaky.py").write_text(FAILING_POTENTIAL)
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    args = ["env=mountain_car", "algo=ac_nn", "scheme=none,pbrs", "scheme.potential=flaky:phi", "seed=0",
            "episodes=1", "env.max_episode_steps=100", "batch_size=1"]
    proc = sweep(tmp_path, *SLURM, *args, "hydra.sweep.dir=f", check=False, env=env)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    failed = [line for line in lines if line.startswith("pba-bench: job ")]
    assert len(failed) == 1 and "scheme=pbrs" in failed[0] and "the potential broke" in failed[0], lines
    assert lines[-1].startswith("pba-bench: error: 1 of 2 jobs failed")
    finished = [p.parent.name for p in (tmp_path / "f").glob("*/summary.json")]
    assert len(finished) == 1 and "scheme=none" in finished[0]  # the job that did not fail kept its run


def test_a_job_that_slurm_kills_is_reported_as_such(tmp_path):
    args = ["scheme=back", "seed=0", "episodes=5", "hydra.launcher.mem_gb=null",
            "+hydra.launcher.additional_parameters.mem=60M"]  # the job's Python alone needs more
    proc = sweep(tmp_path, *SLURM, *args, "hydra.sweep.dir=k", check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    line = proc.stderr.strip().splitlines()[-1]
    assert "ended without a result: it ran out of memory (hydra.launcher.mem_gb)" in line, line
    assert "rerun the same command" in line


def test_a_job_that_reaches_its_time_limit_is_reported_as_such(tmp_path):
    # With a 1-minute limit submitit's warning signal (90 s ahead) comes at once: the job stops soon.
    proc = sweep(tmp_path, "hydra/launcher=slurm", "hydra.launcher.timeout_min=1", "scheme=none", "seed=0",
                 "episodes=50000000", "hydra.sweep.dir=t", check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    # Two races end the same way: submitit's signal handler fails the job from inside (a failed
    # job's line), or Slurm kills it first (state TIMEOUT: the sweep stops with one error line).
    lines = proc.stderr.strip().splitlines()
    named = [line for line in lines if "it reached its time limit (hydra.launcher.timeout_min)" in line]
    assert named and all(line.startswith(("pba-bench: job 1/1 ", "pba-bench: error: ")) for line in lines), lines
    assert lines[-1].startswith("pba-bench: error: ") and len(lines) <= 2, lines


def _newest_summary(folder: Path) -> float:
    return max((p.stat().st_mtime for p in folder.glob("*/summary.json")), default=0.0)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=["sigterm", "sigkill"])
def test_jobs_of_a_stopped_submitter_write_nothing_and_the_resume_gives_the_same_bytes(tmp_path, sig):
    # SIGTERM: the submitter releases the lease on its way out, which cancels its jobs (each ends
    # within seconds, a pending one at its start); SIGKILL: it leaves a dead owner's lease, which
    # its jobs, on its host, see at once (on another host: once the heartbeat is stale).
    args = ["scheme=back", "seed=0-5", "episodes=1500", "batch_size=1"]
    one_at_a_time = [*SLURM, "hydra.launcher.array_parallelism=1"]
    owner = subprocess.Popen([*CLI, *one_at_a_time, *args, "hydra.sweep.dir=s"], cwd=tmp_path, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 600
    while not list((tmp_path / "s").glob("*/summary.json")) and time.time() < deadline:
        time.sleep(0.2)
    assert list((tmp_path / "s").glob("*/summary.json")), "no job finished within 10 minutes"
    owner.send_signal(sig)
    _, err = owner.communicate(timeout=120)
    stopped = time.time()
    if sig == signal.SIGTERM:
        assert owner.returncode == 143 and "terminated (SIGTERM)" in err and "Traceback" not in err, err
        assert not (tmp_path / "s/.lease.json").exists()
    time.sleep(20)  # long enough for the remaining array tasks to start (and end at once)
    assert _newest_summary(tmp_path / "s") < stopped + 6  # nothing written once the lease was gone or dead
    done = len(list((tmp_path / "s").glob("*/summary.json")))
    assert 1 <= done < 6
    resumed = sweep(tmp_path, *SLURM, *args, "hydra.sweep.dir=s")
    assert f"{done} of 6 runs already complete, skipped; launching {6 - done}" in resumed.stdout
    sweep(tmp_path, *args, "hydra.sweep.dir=ref")
    assert curves(tmp_path / "s") == curves(tmp_path / "ref") and len(curves(tmp_path / "ref")) == 6
