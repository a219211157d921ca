"""scripts/write_manifest.py: a study nested inside another keeps its own files."""

import sys
from pathlib import Path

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
