"""Atomic file writes and the run-directory layout.

A run directory holds ``config.yaml`` (resolved), Hydra's ``.hydra/``, ``curve.csv`` and
``summary.json``. ``summary.json`` is written last: its presence marks the run complete.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd

CURVE = "curve.csv"
SUMMARY = "summary.json"
CONFIG = "config.yaml"


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temp file in the same folder and a rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "w", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def remove_stale_temporaries(run_dir: Path) -> None:
    """Delete temp files an interrupted write left behind (they never look like results)."""
    for tmp in Path(run_dir).glob(".*.tmp"):
        tmp.unlink(missing_ok=True)


def curve_csv_text(curve: dict) -> str:
    """The CSV text of a curve: an ``episode`` column (1-based) then the curve's columns in order."""
    n = len(next(iter(curve.values())))
    frame = pd.DataFrame({"episode": range(1, n + 1), **curve})
    return frame.to_csv(index=False, lineterminator="\n")


def write_json(path: Path, obj: dict) -> None:
    write_atomic(path, json.dumps(obj, indent=2, sort_keys=False) + "\n")


def read_summary(run_dir: Path) -> dict | None:
    """The run's summary, or None if the run is not complete."""
    p = Path(run_dir) / SUMMARY
    if not p.is_file():
        return None
    return json.loads(p.read_text())
