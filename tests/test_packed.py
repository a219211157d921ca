"""Packed studies (``pba_bench.packed``): a study's run folders in one archive, byte for byte, that
the report, ``pba-bench-rerun`` and a resumed sweep read as the folders they were."""

import shutil
import subprocess
import sys
import zipfile

import pytest

from pba_bench import packed
from pba_bench.errors import DamagedRunError, NoRunsError
from pba_bench.report.collect import collect

SWEEP = ["-m", "scheme=none,back", "seed=0-1", "episodes=4", "name=s"]


def _files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished 4-run sweep, made once for the module."""
    where = tmp_path_factory.mktemp("sweep")
    subprocess.run([sys.executable, "-m", "pba_bench.cli", *SWEEP], cwd=where, check=True, capture_output=True)
    return where / "outputs"


@pytest.fixture
def study(finished, tmp_path):
    """A copy of the finished sweep in this test's folder: (its folder, its files before packing)."""
    shutil.copytree(finished, tmp_path / "outputs")
    folder = tmp_path / "outputs/sweeps/s"
    return folder, _files(folder)


def test_packing_keeps_every_file_and_the_same_runs_give_the_same_archive(study):
    folder, before = study
    runs = {k for k in before if "/" in k}
    assert packed.pack(folder) == len(runs)
    assert sorted(p.name for p in folder.iterdir()) == sorted([packed.ARCHIVE, *(k for k in before if "/" not in k)])
    archive = (folder / packed.ARCHIVE).read_bytes()
    assert {n: zipfile.ZipFile(folder / packed.ARCHIVE).read(n) for n in runs} == {k: before[k] for k in runs}
    assert packed.subfolders(folder) == sorted({k.split("/")[0] for k in runs})
    assert packed.unpack(folder) == len(runs) and _files(folder) == before
    assert packed.subfolders(folder) == sorted({k.split("/")[0] for k in runs})
    packed.pack(folder)
    assert (folder / packed.ARCHIVE).read_bytes() == archive  # no mtime or order gets into the bytes


def test_the_report_reads_a_packed_study_as_its_folders(study):
    folder, _ = study
    unpacked = collect([folder]).runs.sort_values("run").reset_index(drop=True)
    packed.pack(folder)
    got = collect([folder]).runs.sort_values("run").reset_index(drop=True)
    assert got.drop(columns="run").equals(unpacked.drop(columns="run"))
    assert list(got.run) == list(unpacked.run)  # runs keep their names under the study
    one = next(k for k in got.run if "episodes=4,scheme=back,seed=1" in k)
    assert len(collect([one]).runs) == 1  # a run inside a packed study, by its path
    parent = collect([folder.parent]).runs.sort_values("run").reset_index(drop=True)  # a folder of studies
    assert list(parent.run) == list(unpacked.run)


def test_a_run_inside_a_packed_study_reruns_and_copies_out(study, tmp_path):
    folder, before = study
    packed.pack(folder)
    run = folder / "episodes=4,scheme=back,seed=1"
    assert not run.exists()
    proc = subprocess.run([sys.executable, "-m", "pba_bench.rerun", str(run)], capture_output=True, text=True)
    assert proc.returncode == 0 and "matches bit for bit" in proc.stdout and str(run) in proc.stdout, proc.stdout
    packed.copy(run, tmp_path / "copy")
    assert _files(tmp_path / "copy") == {k.split("/", 1)[1]: v for k, v in before.items()
                                          if k.startswith("episodes=4,scheme=back,seed=1/")}


def test_a_resumed_sweep_unpacks_the_study_and_finds_it_complete(study, tmp_path):
    folder, before = study
    packed.pack(folder)
    proc = subprocess.run([sys.executable, "-m", "pba_bench.cli", *SWEEP], cwd=tmp_path, capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stderr
    assert "unpacked" in proc.stdout and "4 of 4 runs already complete, skipped; launching 0" in proc.stdout
    assert not (folder / packed.ARCHIVE).exists()
    assert {k: v for k, v in _files(folder).items() if "/" in k and not k.startswith(".batches")} == \
        {k: v for k, v in before.items() if "/" in k and not k.startswith(".batches")}


def test_an_interrupted_unpack_is_finished_by_the_next_one_and_a_damaged_archive_is_named(study):
    folder, before = study
    packed.pack(folder)
    (folder / "episodes=4,scheme=none,seed=0").mkdir()
    (folder / "episodes=4,scheme=none,seed=0/summary.json").write_text("{")  # half-written when the unpack stopped
    packed.unpack(folder)
    assert _files(folder) == before
    packed.pack(folder)
    (folder / packed.ARCHIVE).write_bytes(b"not a zip")
    with pytest.raises(NoRunsError, match=f"{packed.ARCHIVE} unreadable"):
        collect([folder])
