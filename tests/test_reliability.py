"""Faults and hostile input, injected: nothing lost, nothing stale, nothing let in (docs/reliability.md).

Each test reproduces one case of issue 40 first — a killed owner, a second sweep into one folder,
a hostile archive, a changed module, an edited record, an awkward folder — and checks the promise."""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pandas as pd
import pytest
from composing import compose

from pba_bench import build, files, lease, packed, runner, sweep
from pba_bench.errors import DamagedRunError, LearnerError, NoRunsError, SummaryMismatchError

CLI = [sys.executable, "-m", "pba_bench.cli"]
QUICK = ["episodes=5"]


def cli(cwd, *args, timeout=300):
    return subprocess.run([*CLI, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def one_error_line(proc) -> str:
    """The one line a failed command prints (no traceback)."""
    assert proc.returncode != 0 and "Traceback" not in proc.stderr, proc.stderr
    lines = [line for line in proc.stderr.strip().splitlines() if "pba-bench" in line and "error" in line]
    assert len(lines) == 1, proc.stderr
    return lines[0]


def curves(folder: Path) -> dict[str, bytes]:
    return {p.parent.name: p.read_bytes() for p in sorted(folder.glob("*/curve.csv"))}


# --- 1: a killed owner's workers ------------------------------------------------------------------

def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out]


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
    except OSError:
        return ""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_killing_a_parallel_sweeps_owner_stops_its_workers_and_the_rerun_gives_the_same_bytes(tmp_path):
    args = ["-m", "hydra/launcher=parallel", "hydra.launcher.n_jobs=2", "batch_size=1", "seed=0-3",
            "episodes=100000", "name=k"]
    owner = subprocess.Popen([*CLI, *args], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 120
    workers = []
    while time.time() < deadline and len(workers) < 2:
        workers = [w for c in _children(owner.pid) for w in [c, *_children(c)]]
        workers = [w for w in workers if "loky" in _cmdline(w) and "resource_tracker" not in _cmdline(w)]
        time.sleep(0.2)
    assert workers, "the parallel launcher started no workers"
    time.sleep(1.0)
    owner.kill()  # kill -9 of the main process: no cleanup of any kind
    killed_at = time.time()
    owner.wait()
    for w in workers:
        for _ in range(100):
            if not _alive(w):
                break
            time.sleep(0.1)
        assert not _alive(w), f"worker {w} outlived its sweep"
    written_after = [p for p in (tmp_path / "outputs/sweeps/k").glob("*/summary.json")
                     if p.stat().st_mtime > killed_at + 0.5]
    assert not written_after
    again = cli(tmp_path, *args, timeout=600)  # the dead owner's lease is stale: taken over, the rest trained
    assert again.returncode == 0, again.stderr
    solo = cli(tmp_path, "-m", "seed=0-3", "episodes=100000", "name=ref", timeout=600)
    assert solo.returncode == 0, solo.stderr
    assert curves(tmp_path / "outputs/sweeps/k") == curves(tmp_path / "outputs/sweeps/ref")


# --- 3: two sweeps into one folder ----------------------------------------------------------------

def test_a_second_sweep_into_a_live_sweeps_folder_is_one_line_naming_the_owner(tmp_path):
    folder = tmp_path / "outputs/sweeps/two"
    holder = lease.Lease(folder)
    holder.acquire()  # a live sweep holds it (this process)
    try:
        proc = cli(tmp_path, "-m", "seed=0-1", *QUICK, "name=two")
        line = one_error_line(proc)
        assert f"is in use by another sweep (pid {os.getpid()}" in line and "choose another name=" in line
        assert not list(folder.glob("*/summary.json"))  # it trained nothing
    finally:
        holder.release()
    assert cli(tmp_path, "-m", "seed=0-1", *QUICK, "name=two").returncode == 0


def test_a_job_whose_lease_is_gone_writes_nothing(tmp_path):
    run_dir = tmp_path / "run"
    ticket = lease.Ticket(str(tmp_path / lease.LEASE), "0" * 16)  # its sweep has ended
    with pytest.raises(Exception, match="this job writes nothing"):
        runner.run_batch([(compose(QUICK), run_dir, QUICK)], ticket=ticket)
    assert not run_dir.exists()


# --- 2, 10, 12: archives ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory):
    """A finished 2-run sweep (made once): its folder."""
    where = tmp_path_factory.mktemp("small")
    proc = cli(where, "-m", "seed=0-1", *QUICK, "name=s")
    assert proc.returncode == 0, proc.stderr
    return where / "outputs/sweeps/s"


def test_a_runs_zip_in_a_parent_folder_is_never_read_nor_unpacked(small_sweep, tmp_path):
    home = tmp_path / "home"
    shutil.copytree(small_sweep, home / "outputs/sweeps/s")
    (home / "data").mkdir()
    (home / "data/a.txt").write_text("mine")
    with zipfile.ZipFile(home / "runs.zip", "w") as zf:  # a user's own archive, unrelated
        zf.writestr("data/a.txt", "overwritten")
        zf.writestr("outputs/sweeps/s/x/summary.json", "{}")
    proc = cli(home, "-m", "seed=0-1", *QUICK, "name=s")
    assert proc.returncode == 0 and "2 of 2 runs already complete" in proc.stdout, proc.stderr
    assert (home / "runs.zip").is_file() and (home / "data/a.txt").read_text() == "mine"
    assert packed.archive_for(home / "outputs/sweeps/s") is None


def test_an_archive_member_that_would_write_outside_is_refused_and_nothing_is_written(tmp_path):
    study = tmp_path / "study"
    study.mkdir()
    with zipfile.ZipFile(study / packed.ARCHIVE, "w") as zf:
        link = zipfile.ZipInfo("run/evil")
        link.external_attr = 0o120777 << 16  # a symbolic link member
        zf.writestr(link, "/etc")
        zf.writestr("run/evil/passwd", "x")
    with pytest.raises(DamagedRunError, match="a symbolic link.*could write outside its study"):
        packed.unpack(study)
    assert sorted(p.name for p in study.iterdir()) == [packed.ARCHIVE]


def test_a_damaged_member_is_named_and_the_study_is_left_as_it_was(small_sweep, tmp_path):
    study = tmp_path / "s"
    shutil.copytree(small_sweep, study)
    packed.pack(study)
    data = bytearray((study / packed.ARCHIVE).read_bytes())
    with zipfile.ZipFile(study / packed.ARCHIVE) as zf:
        member = next(m for m in zf.infolist() if m.filename.endswith("curve.csv"))
    start = member.header_offset + 30 + len(member.filename) + len(member.extra)
    data[start + 5] ^= 0xFF  # one flipped byte inside the compressed data
    (study / packed.ARCHIVE).write_bytes(bytes(data))
    before = sorted(p.relative_to(study).as_posix() for p in study.rglob("*"))
    with pytest.raises(DamagedRunError, match=f"{packed.ARCHIVE} is damaged: member .*curve.csv"):
        packed.unpack(study)
    assert sorted(p.relative_to(study).as_posix() for p in study.rglob("*")) == before
    other = tmp_path / "other"
    shutil.copytree(small_sweep, other)
    collection = __import__("pba_bench.report.collect", fromlist=["collect"]).collect([tmp_path])
    assert len(collection.runs) == 2 and any("is damaged" in p for p in collection.problems)


@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_a_resume_keeps_a_committed_studys_job_specs_so_a_repack_gives_the_same_archive(small_sweep, tmp_path):
    study = tmp_path / "outputs/sweeps/s"
    shutil.copytree(small_sweep, study)
    (study / ".batches").mkdir(exist_ok=True)
    (study / ".batches/0000.json").write_text('{"members": []}\n')  # as committed studies hold them
    packed.pack(study)
    committed = (study / packed.ARCHIVE).read_bytes()
    proc = cli(tmp_path, "-m", "seed=0-1", *QUICK, "name=s")
    assert proc.returncode == 0 and "unpacked" in proc.stdout, proc.stderr
    packed.pack(study)
    assert (study / packed.ARCHIVE).read_bytes() == committed


# --- 4: awkward paths -------------------------------------------------------------------------------

def test_a_sweep_runs_in_a_folder_named_like_exp_jose_1(tmp_path):
    odd = tmp_path / "exp (josé), #1 [a=b] ~x & 'y'"
    odd.mkdir()
    proc = cli(odd, "-m", "seed=0-1", *QUICK, "name=n")
    assert proc.returncode == 0, proc.stderr
    assert len(list((odd / "outputs/sweeps/n").glob("*/summary.json"))) == 2


# --- 5: changed user modules ------------------------------------------------------------------------

@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_a_changed_potential_module_invalidates_its_runs(tmp_path):
    phi = tmp_path / "my_phi.py"
    phi.write_text("def phi(obs, action, info):\n    return 0.5\n")
    args = ["-m", "scheme=back", "scheme.potential=my_phi:phi", "seed=0-1", *QUICK, "name=p"]
    assert cli(tmp_path, *args).returncode == 0
    assert "2 of 2 runs already complete" in cli(tmp_path, *args).stdout
    phi.write_text("def phi(obs, action, info):\n    return 0.75\n")
    line = one_error_line(cli(tmp_path, *args))
    assert "another version of the code it calls (scheme.potential=my_phi:phi" in line


def test_potential_keys_a_scheme_never_reads_are_recorded_as_null_and_never_imported(tmp_path):
    proc = cli(tmp_path, "scheme=back", "scheme.state_potential=os:system", *QUICK, "hydra.run.dir=r")
    assert proc.returncode == 0, proc.stderr
    data, _ = build.read_recorded_data(tmp_path / "r/config.yaml")
    assert data["scheme"]["state_potential"] is None and data["scheme"]["potential"].endswith("puddle_jump_pba")


# --- 6: a learner's own numbers are checked ---------------------------------------------------------

LEARNER = '''
import sys
import numpy as np

def train(env, *, seed, episodes, gamma):
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    out = []
    for _ in range(episodes):
        shaped, t, done = 0.0, 0, False
        while not done:
            obs, r, term, trunc, info = env.step(int(rng.integers(env.action_space.n)))
            shaped, t, done = shaped + r, t + 1, term or trunc
        out.append({{"env_return": shaped, "length": t, "terminated": term}})
        env.reset()
    return {ret}
'''


def test_an_external_learner_reporting_the_shaped_return_as_env_return_is_refused(tmp_path, monkeypatch):
    (tmp_path / "shaped_learner.py").write_text(LEARNER.format(ret="out"))
    monkeypatch.syspath_prepend(str(tmp_path))
    cfg = compose(["env=cartpole", "algo=external", "algo.train=shaped_learner:train", "scheme=pbrs", "episodes=3",
                   "env.max_episode_steps=30"])
    with pytest.raises(LearnerError, match=r"episode 1 has env_return=.*\(the shaped return\), but the env's own"):
        runner.run(cfg, tmp_path / "run")


# --- 7: records checked before they are trusted -------------------------------------------------------

@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_an_edited_summary_is_named_by_report_and_rerun_and_repaired_by_resume(small_sweep, tmp_path):
    study = tmp_path / "outputs/sweeps/s"
    shutil.copytree(small_sweep, study)
    run_dir = sorted(study.glob("*/summary.json"))[0].parent
    summary = json.loads((run_dir / "summary.json").read_text())
    (run_dir / "summary.json").write_text(json.dumps({**summary, "success_rate_last_50": 1.0}))
    with pytest.raises(DamagedRunError, match="does not match its checksum"):
        files.read_summary(run_dir)
    proc = subprocess.run([sys.executable, "-m", "pba_bench.rerun", str(run_dir)], capture_output=True, text=True)
    assert proc.returncode == 1 and "summary.json does not match its checksum" in proc.stdout
    proc = cli(tmp_path, "-m", "seed=0-1", *QUICK, "name=s")
    assert f"repairing {run_dir}: summary.json does not match its checksum" in proc.stdout
    timeless = lambda d: {k: v for k, v in d.items() if k != "timing"}  # noqa: E731
    assert timeless(json.loads((run_dir / "summary.json").read_text())) == timeless(summary)


def test_a_curve_edited_in_value_is_caught_against_its_summary(small_sweep, tmp_path):
    run_dir = tmp_path / "run"
    shutil.copytree(sorted(small_sweep.glob("*/summary.json"))[0].parent, run_dir)
    curve = pd.read_csv(run_dir / "curve.csv")
    curve.loc[0, "env_return"] += 1000.0
    curve.to_csv(run_dir / "curve.csv", index=False)
    cfg, _ = build.read_recorded(run_dir / "config.yaml")
    with pytest.raises(SummaryMismatchError, match="mean_return_first_100"):
        sweep.check_against_curve(files.read_summary(run_dir), files.read_curve(run_dir), cfg)
    assert "mean_return_first_100" in sweep.incomplete_reason(run_dir, cfg)


def test_a_report_over_the_same_runs_twice_counts_each_once(small_sweep, tmp_path):
    from pba_bench.report.collect import collect

    run = sorted(small_sweep.glob("*/summary.json"))[0].parent
    assert len(collect([small_sweep, small_sweep, run]).runs) == 2


def test_a_stored_configs_interpolation_is_never_resolved(small_sweep, tmp_path):
    run_dir = tmp_path / "run"
    shutil.copytree(sorted(small_sweep.glob("*/summary.json"))[0].parent, run_dir)
    data = files.yaml_data((run_dir / "config.yaml").read_text())
    record = data.pop("record")
    body = files.yaml_text({**data, "name": "${oc.env:HOME}"})
    record["config_sha256"] = build._digest(body)  # a forged record with a valid checksum
    (run_dir / "config.yaml").write_text(files.yaml_text({"record": record}) + body)
    with pytest.raises(DamagedRunError, match=r"holds an interpolation \('\$\{oc.env:HOME\}'\).*never resolved"):
        build.read_recorded_data(run_dir / "config.yaml")


# --- 8, 9, 11, 13: input and exits ------------------------------------------------------------------

@pytest.mark.parametrize("args, says", [
    (["name=../../x"], "name=../../x is not allowed: a relative folder name under outputs/sweeps/"),
    (["name=/tmp/x"], "name=/tmp/x is not allowed"),
    (["seed=0-10000000000"], "seed=0-10000000000 is not allowed: a range of 10,000,000,001 values"),
    (["episodes=1000000000000"], "episodes=1000000000000 is not allowed: an integer in [1, "),
    (["batch_spec=../../etc/x"], "batch_spec=../../etc/x is not allowed: it is set by the sweeper"),
])
def test_hostile_or_huge_values_are_one_line_before_any_work(tmp_path, args, says):
    proc = cli(tmp_path, "-m", *args, timeout=60)
    assert says in one_error_line(proc)
    assert not (tmp_path / "outputs").exists() or not list((tmp_path / "outputs").rglob("summary.json"))


def test_a_repeated_seed_trains_once(tmp_path):
    proc = cli(tmp_path, "-m", "seed=0-2,1", *QUICK, "name=r")
    assert proc.returncode == 0, proc.stderr
    assert len(re.findall(r"^\[\d/3\] ", proc.stdout, flags=re.M)) == 3


@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_a_learner_calling_sys_exit_fails_the_sweep(tmp_path):
    (tmp_path / "quitter.py").write_text(LEARNER.format(ret="out") + "\n\ndef quit(env, **kw):\n    sys.exit(0)\n")
    proc = cli(tmp_path, "-m", "env=cartpole", "algo=external", "algo.train=quitter:quit", "seed=0", "episodes=2",
               "name=q")
    assert proc.returncode != 0
    assert "the learner called sys.exit(0) during training" in proc.stderr


@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_a_report_that_cannot_be_written_is_a_failure(tmp_path):
    (tmp_path / "outputs/sweeps/w/convergence_table.md").mkdir(parents=True)  # in the report's way
    proc = cli(tmp_path, "-m", "seed=0-1", *QUICK, "name=w")
    line = one_error_line(proc)
    assert "runs are complete but its report could not be written" in line
    assert len(list((tmp_path / "outputs/sweeps/w").glob("*/summary.json"))) == 2


@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_an_unwritable_run_folder_and_ctrl_c_are_one_line(tmp_path):
    (tmp_path / "afile").write_text("")
    line = one_error_line(cli(tmp_path, *QUICK, "hydra.run.dir=afile/run"))
    assert "afile" in line
    proc = subprocess.Popen([*CLI, "episodes=2000000", "progress=false", "hydra.run.dir=long"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    for _ in range(600):  # until it trains: its record is written before the first episode
        if (tmp_path / "long/config.yaml").is_file():
            break
        time.sleep(0.1)
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "Traceback" not in err and "interrupted (Ctrl-C)" in err, err


def test_report_of_a_missing_folder_says_so(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "pba_bench.report.cli", str(tmp_path / "nonexistent")],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "no such folder" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_rerun_and_eval_find_modules_in_the_working_folder(tmp_path):
    (tmp_path / "here_phi.py").write_text("def phi(obs, action, info):\n    return 0.25\n")
    assert cli(tmp_path, "scheme=back", "scheme.potential=here_phi:phi", *QUICK, "hydra.run.dir=r").returncode == 0
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"} | (
        {"PYTHONPATH": os.environ["PYTHONPATH"]} if "PYTHONPATH" in os.environ else {})
    for command in (["pba-bench-rerun", "r"], ["pba-bench-eval", "r", "--episodes", "1"]):
        exe = Path(sys.executable).parent / command[0]
        proc = subprocess.run([str(exe), *command[1:]], cwd=tmp_path, capture_output=True, text=True, env=env)
        assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr


@pytest.mark.slow  # end to end, several commands (pytest -m slow; .ci/run runs it)
def test_a_foreign_or_empty_saved_policy_is_refused(tmp_path):
    assert cli(tmp_path, *QUICK, "hydra.run.dir=a").returncode == 0
    assert cli(tmp_path, *QUICK, "seed=1", "hydra.run.dir=b").returncode == 0
    evaluate = [str(Path(sys.executable).parent / "pba-bench-eval"), "a", "--episodes", "1"]
    assert subprocess.run(evaluate, cwd=tmp_path, capture_output=True, text=True).returncode == 0
    shutil.copy(tmp_path / "b/policy.npz", tmp_path / "a/policy.npz")
    proc = subprocess.run(evaluate, cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 2 and "is not the file this run saved" in proc.stderr, proc.stderr
    shutil.copy(tmp_path / "b/policy.json", tmp_path / "a/policy.json")
    proc = subprocess.run(evaluate, cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 2 and "made by another run" in proc.stderr, proc.stderr


def test_a_lockstep_batch_hands_over_each_member_as_it_finishes(tmp_path):
    from pba_bench.trainers import ac_nn

    runs = [build.make_run(compose(["env=mountain_car", "algo=ac_nn", f"seed={s}", "episodes=3",
                                    "env.max_episode_steps=40" if s else "env.max_episode_steps=40"]))
            for s in (0, 1, 2)]
    handed = []
    results = ac_nn.train_batch_runs(runs, on_done=lambda i, r: handed.append((i, r)))
    assert sorted(i for i, _ in handed) == [0, 1, 2]
    for i, result in handed:
        assert all((result.curve[k] == results[i].curve[k]).all() for k in results[i].curve)
