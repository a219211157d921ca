"""scripts/write_manifest.py: a study nested inside another keeps its own files; every committed
MANIFEST's curve hashes hold for the committed curves, packed or not; every committed archive is the
one packing its runs gives."""

import gzip
import hashlib
import shutil
import sys
from pathlib import Path

import pytest

from pba_bench import packed

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
import write_manifest  # noqa: E402


def test_a_nested_study_with_its_own_manifest_is_left_to_it(tmp_path):
    for rel in ("a/run/curve.csv", "mountain_car/MANIFEST", "mountain_car/table1/run/curve.csv", "b/curve.csv"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text("x")
    found = [p.relative_to(tmp_path).as_posix() for p in write_manifest.own(tmp_path, "curve.csv")]
    assert found == ["a/run/curve.csv", "b/curve.csv"]
    (tmp_path / "mountain_car/MANIFEST").unlink()  # not yet a study of its own: the outer one lists it
    assert len(write_manifest.own(tmp_path, "curve.csv")) == 3


ROOT = Path(__file__).resolve().parents[1]
MANIFESTS = sorted((ROOT / "outputs").rglob("MANIFEST"))


def _kept_curves(out: Path) -> dict[str, str]:
    """The study ``out``'s own kept curves (nested studies aside), on disk or in its packed studies'
    ``runs.zip``: the path of each curve.csv relative to ``out`` -> the SHA-256 of its uncompressed bytes."""
    found = {}

    def add(base: Path, folder: Path, gzipped: list[Path]) -> None:
        for gz in gzipped:
            curve = (base / gz.relative_to(folder)).with_name("curve.csv").relative_to(out).as_posix()
            found[curve] = hashlib.sha256(gzip.decompress(gz.read_bytes())).hexdigest()

    add(out, out, write_manifest.own(out, "curve.csv.gz"))
    for archive in write_manifest.own(out, packed.ARCHIVE):
        with packed.readable(archive.parent) as folder:  # the study's own archive, read as its folders
            add(archive.parent, folder, sorted(folder.rglob("curve.csv.gz")))
    return found


@pytest.mark.slow  # reads every committed archive (about 15 s)
@pytest.mark.parametrize("manifest", MANIFESTS, ids=lambda p: str(p.parent.relative_to(ROOT)))
def test_every_committed_manifest_lists_exactly_its_study_s_curves_with_their_hashes(manifest):
    lines = manifest.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("curves ("))
    listed = dict(line.strip().rsplit(": ", 1) for line in lines[start + 1:])
    assert _kept_curves(manifest.parent) == listed  # packing keeps the bytes the hashes were taken of


@pytest.mark.slow  # unpacks and repacks every committed archive
@pytest.mark.parametrize("archive", sorted((ROOT / "outputs").rglob(packed.ARCHIVE)),
                         ids=lambda p: str(p.parent.relative_to(ROOT)))
def test_every_committed_archive_is_the_one_packing_its_runs_gives(archive, tmp_path):
    study = tmp_path / archive.parent.name
    study.mkdir()
    shutil.copy(archive, study / packed.ARCHIVE)
    n = packed.unpack(study)
    assert packed.pack(study) == n
    assert (study / packed.ARCHIVE).read_bytes() == archive.read_bytes()  # so a repack after a resume changes nothing
