"""scripts/claims.py: every claim block of the README and the docs matches its rendering from the
committed result files, and the check fails on a tampered number, a removed block or a missing source."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import claims  # noqa: E402

from pba_bench.report import verdict  # noqa: E402


def test_the_committed_docs_match_their_sources():
    done = subprocess.run([sys.executable, "scripts/claims.py", "--check"], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


@pytest.fixture
def docs(tmp_path):
    for rel in claims.DOCS:
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / rel, tmp_path / rel)
    return tmp_path


def test_a_tampered_number_fails_the_check(docs):
    readme = docs / "README.md"
    text = readme.read_text()
    start = text.index("<!-- claims:paper -->")
    assert "10 % (3–26 %)" in text[start:]
    readme.write_text(text[:start] + text[start:].replace("10 % (3–26 %)", "12 % (3–26 %)", 1))
    assert claims.check(docs) == ["README.md: block 'paper' differs from its sources (python scripts/claims.py)"]
    done = subprocess.run([sys.executable, "scripts/claims.py", "--check", "--docs", str(docs)], cwd=ROOT,
                          capture_output=True, text=True)
    assert done.returncode == 1 and "block 'paper' differs" in done.stdout


def test_a_number_added_by_hand_or_a_block_removed_fails(docs):
    results = docs / "docs/results.md"
    text = results.read_text()
    results.write_text(text.replace("<!-- /claims:mc-table1 -->", "| extra | 99 % |\n<!-- /claims:mc-table1 -->", 1))
    assert claims.check(docs) == ["docs/results.md: block 'mc-table1' differs from its sources (python scripts/claims.py)"]
    results.write_text(text.replace("<!-- claims:rule -->", "", 1))
    assert "docs/results.md: block 'rule' missing" in claims.check(docs)


def test_a_block_without_a_source_fails(docs, monkeypatch):
    suite = docs / "docs/suite.md"
    suite.write_text(suite.read_text() + "\n<!-- claims:wall.nowhere --><!-- /claims:wall.nowhere -->\n")
    assert claims.check(docs) == ["docs/suite.md: block 'wall.nowhere' has no source: outputs/nowhere/MANIFEST: source missing"]
    monkeypatch.setattr(claims, "ROOT", docs)  # no committed results at all: every source is missing
    assert all("has no source" in p for p in claims.check(docs))


def test_the_verdict_rule():
    assert verdict.verdict(10, 3, 26, 30) == "agree"
    assert verdict.verdict(40, 24, 76, 30) == "inconclusive"  # Table 1 look-ahead under authors_code
    assert verdict.verdict(93.2, 66.9, 88.3, 9.3) == "disagree"  # the notebook's last-episode mean
    assert verdict.verdict(1.0, np.nan, np.nan, 1) == "inconclusive"
    assert verdict.combined(["agree", "inconclusive", "disagree"]) == "disagree"
    assert verdict.combined(["agree", "inconclusive"]) == "inconclusive"
    assert np.allclose(verdict.bh([0.01, np.nan, 0.04]), [0.02, np.nan, 0.04], equal_nan=True)
    assert verdict.bold_if_significant("+30", 0.68) == "+30" and verdict.bold_if_significant("+62", 0.0005) == "**+62**"
