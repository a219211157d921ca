"""Damaged run folders: every reader names the damage in one line and never shows a traceback; a
resumed sweep retrains each damaged run in place and ends equal to an undamaged sweep."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

CLI = [sys.executable, "-m", "pba_bench.cli"]
SWEEP = ["-m", "scheme=back", "seed=0-5", "episodes=5"]
FILES = ("summary.json", "config.yaml", "curve.csv")
KINDS = ("empty", "truncated", "unparsable", "missing", "directory")


def damage(path: Path, kind: str) -> None:
    """Damage one file of a run the way disks, sync tools and interrupted copies do."""
    text = path.read_bytes()
    if kind == "empty":
        path.write_bytes(b"")
    elif kind == "truncated":  # half the bytes; for curve.csv, also the wrong number of rows
        path.write_bytes(text[: len(text) // 2])
    elif kind == "unparsable":
        path.write_bytes({"summary.json": b"{\"status\": ok", "config.yaml": b"env: [unclosed\n  - :",
                          "curve.csv": b"\x00\xff\x00 not a csv\n\"\n"}[path.name])
    elif kind == "missing":
        path.unlink()
    elif kind == "directory":
        path.unlink()
        path.mkdir()
        (path / "stray").write_text("x")


def run(cwd, *args):
    return subprocess.run([*CLI, *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def run_files(run_dir: Path) -> dict:
    """What must equal an undamaged sweep's: the curve and config bytes, the summary but its timing."""
    summary = json.loads((run_dir / "summary.json").read_text())
    summary.pop("timing")
    return {"curve": (run_dir / "curve.csv").read_bytes(), "config": (run_dir / "config.yaml").read_bytes(),
            "summary": summary}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An undamaged sweep of six runs (one per damage kind and one left intact)."""
    cwd = tmp_path_factory.mktemp("ref")
    proc = run(cwd, *SWEEP, "hydra.sweep.dir=ref")
    assert proc.returncode == 0, proc.stderr
    runs = sorted(p for p in (cwd / "ref").iterdir() if (p / "summary.json").is_file())
    assert len(runs) == 6
    return cwd / "ref", runs


def damaged_copy(reference, tmp_path, name: str) -> tuple[Path, list[Path]]:
    """A copy of the reference sweep with run k damaged by kind k in file ``name``."""
    ref_dir, ref_runs = reference
    copy = tmp_path / "sweep"
    shutil.copytree(ref_dir, copy)
    runs = [copy / r.name for r in ref_runs]
    for run_dir, kind in zip(runs, KINDS):
        damage(run_dir / name, kind)
    return copy, runs


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
@pytest.mark.parametrize("name", FILES)
def test_a_resumed_sweep_repairs_each_damaged_run_in_place(reference, tmp_path, name):
    copy, runs = damaged_copy(reference, tmp_path, name)
    proc = run(tmp_path, *SWEEP, f"hydra.sweep.dir={copy}")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    repaired = [line for line in proc.stdout.splitlines() if line.startswith("pba-bench: repairing ")]
    assert len(repaired) == len(KINDS), proc.stdout
    for run_dir, line in zip(runs, repaired):
        assert f"repairing {run_dir}: {name}" in line, line
    assert f"1 of 6 runs already complete, skipped; launching {len(KINDS)}" in proc.stdout
    for run_dir, ref_run in zip(runs, reference[1]):
        assert run_files(run_dir) == run_files(ref_run), run_dir.name


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_a_complete_run_made_with_another_config_still_stops_the_sweep(tmp_path):
    same_folders = ["-m", "seed=0-1", "episodes=5", "hydra.sweep.dir=s", "hydra.sweep.subdir=s${seed}"]
    assert run(tmp_path, *same_folders, "algo.lr_actor=0.3").returncode == 0
    proc = run(tmp_path, *same_folders)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "holds a complete run made with a different config (algo.lr_actor: 0.3 -> 0.2)" in proc.stderr


def test_a_hand_edited_config_is_a_damaged_record_and_is_retrained(reference, tmp_path):
    copy = tmp_path / "sweep"
    shutil.copytree(reference[0], copy)
    edited = copy / reference[1][0].name
    (edited / "config.yaml").write_text((edited / "config.yaml").read_text().replace("lr_actor: 0.2", "lr_actor: 0.3"))
    proc = run(tmp_path, *SWEEP, f"hydra.sweep.dir={copy}")
    assert proc.returncode == 0, proc.stderr
    assert f"repairing {edited}: config.yaml does not match its record's checksum (truncated or edited)" in proc.stdout
    assert run_files(edited) == run_files(reference[1][0])


@pytest.mark.parametrize("name", FILES)
def test_rerun_names_each_damaged_run_in_one_line(reference, tmp_path, name):
    _, runs = damaged_copy(reference, tmp_path, name)
    proc = subprocess.run([sys.executable, "-m", "pba_bench.rerun", *map(str, runs)], capture_output=True, text=True,
                          timeout=600)
    assert "Traceback" not in proc.stderr and not proc.stderr.strip(), proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == len(runs)
    for run_dir, line in zip(runs, lines):
        assert line.startswith(f"{run_dir}: ")
    # a rerun checks the summary as well as the curve: every damaged file is named, the intact run matches
    assert proc.returncode == 1
    assert all(name in line for line in lines[:len(KINDS)]), lines
    assert "matches bit for bit" in lines[-1]


@pytest.mark.parametrize("name", FILES)
def test_report_names_each_damaged_run_and_reports_the_rest(reference, tmp_path, name):
    copy, runs = damaged_copy(reference, tmp_path, name)
    proc = subprocess.run([sys.executable, "-m", "pba_bench.report.cli", str(copy), "--out", str(tmp_path / "rep")],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
    notes = [line for line in proc.stderr.splitlines() if line.startswith("pba-bench-report: note: ")]
    for run_dir in runs[:len(KINDS)]:
        mine = [line for line in notes if str(run_dir) in line]
        assert len(mine) == 1 and name in mine[0], (run_dir.name, notes)
    assert (tmp_path / "rep/convergence_table.md").is_file()
