"""Atomic file writes and the run-directory layout.

A run directory holds ``config.yaml`` (resolved), Hydra's ``.hydra/``, ``curve.csv`` and
``summary.json``. ``summary.json`` is written last: its presence marks the run complete.
"""

from __future__ import annotations

import gzip
import hashlib
import io
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd
import yaml
from omegaconf._utils import get_omega_conf_dumper, get_yaml_loader

from pba_bench.errors import DamagedRunError

CURVE = "curve.csv"
SUMMARY = "summary.json"
CONFIG = "config.yaml"
EVAL = "eval.csv"  # evaluation points (pba_bench.trainers.evaluation), only when eval_every > 0
DIAGNOSTICS = "diagnostics.csv"  # per-episode means of the updates' quantities; not part of completeness
# Left by scripts/write_manifest.py where it removed a run's curve on purpose (committed results
# keep some sweeps' summaries only): such a run is complete without its curve.
PRUNED = "curve.pruned"
PRUNED_TEXT = ("curve.csv of this run was removed on purpose by scripts/write_manifest.py (this folder keeps "
               "the summaries of this sweep only); summary.json holds its statistics\n")


def write_atomic(path: Path, text: str | bytes) -> None:
    """Write ``text`` (or bytes) to ``path`` through a temp file in the same folder and a rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        if isinstance(text, bytes):
            tmp.write_bytes(text)
        else:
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


def table_csv_text(columns: dict) -> str:
    """The CSV text of equal-length columns, in order (``eval.csv``; ``curve.csv`` through ``curve_csv_text``)."""
    return pd.DataFrame(columns).to_csv(index=False, lineterminator="\n")


def curve_csv_text(curve: dict) -> str:
    """The CSV text of a curve: an ``episode`` column (1-based) then the curve's columns in order."""
    n = len(next(iter(curve.values())))
    return table_csv_text({"episode": range(1, n + 1), **curve})


# libyaml's emitter and parser with OmegaConf's rules (its quoting of strings that read as numbers
# or booleans; its float and no-timestamp resolvers): the same text as OmegaConf.to_yaml and the same
# data as OmegaConf's loader, 4-20x faster, which is most of a big gridworld sweep's bookkeeping.
# tests/test_files.py holds them to OmegaConf's own output.
_CDumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_CLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Dumper(_CDumper):
    pass


class _Loader(_CLoader):
    pass


_Dumper.add_representer(str, get_omega_conf_dumper().yaml_representers[str])
_Dumper.add_multi_representer(dict, yaml.representer.SafeRepresenter.represent_dict)  # config.Plain too
_Loader.yaml_implicit_resolvers = get_yaml_loader().yaml_implicit_resolvers


def yaml_text(data: Any) -> str:
    """``OmegaConf.to_yaml(OmegaConf.create(data))`` of plain data (dicts, lists, scalars), byte for byte."""
    return yaml.dump(data, Dumper=_Dumper, default_flow_style=False, allow_unicode=True, sort_keys=False)


def yaml_data(text: str | bytes) -> Any:
    """Plain data of YAML text as OmegaConf reads it (its float and timestamp rules)."""
    return yaml.load(text, Loader=_Loader)


def write_json(path: Path, obj: dict) -> None:
    write_atomic(path, json.dumps(obj, indent=2, sort_keys=False) + "\n")


def read_record_file(path: Path, parse: Callable[[bytes], Any]) -> Any:
    """``parse(bytes)`` of one file of a run record; ``DamagedRunError`` naming the file and what is
    wrong: missing, a directory, empty, or unreadable (``parse`` raised)."""
    path = Path(path)
    if path.is_dir():
        raise DamagedRunError(f"{path.name} is a directory")
    if not path.is_file():
        raise DamagedRunError(f"{path.name} missing")
    data = path.read_bytes()
    if not data.strip():
        raise DamagedRunError(f"{path.name} is empty")
    try:
        return parse(data)
    except Exception as exc:  # any parser's error means the same: the bytes are not what we wrote
        raise DamagedRunError(f"{path.name} unreadable ({type(exc).__name__})") from None


def _json_object(data: bytes) -> dict:
    obj = json.loads(data)
    if not isinstance(obj, dict):
        raise ValueError("not a JSON object")
    return obj


SUMMARY_DIGEST = "summary_sha256"  # the summary's own checksum (timing left out: it never repeats)


def summary_digest(summary: dict) -> str:
    """SHA-256 of a summary's canonical JSON, its timing and its own checksum left out."""
    body = {k: v for k, v in summary.items() if k not in ("timing", SUMMARY_DIGEST)}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def write_summary(run_dir: Path, summary: dict) -> dict:
    """Write ``summary.json`` with its checksum (last of a run's files: it marks the run complete); the summary written."""
    sealed = {**summary, SUMMARY_DIGEST: summary_digest(summary)}
    write_json(Path(run_dir) / SUMMARY, sealed)
    return sealed


def read_summary(run_dir: Path) -> dict:
    """The run's ``summary.json`` as a dict; ``DamagedRunError`` if missing, damaged, or not matching
    its checksum (edited; summaries written before checksums have none, and are checked against
    their curve instead: ``sweep.check_against_curve``)."""
    summary = read_record_file(Path(run_dir) / SUMMARY, _json_object)
    if SUMMARY_DIGEST in summary and summary[SUMMARY_DIGEST] != summary_digest(summary):
        raise DamagedRunError(f"{SUMMARY} does not match its checksum (edited)")
    return summary


def curve_path(run_dir: Path) -> Path:
    """``curve.csv``, or its gzip-packed ``curve.csv.gz`` when only that exists (committed results)."""
    plain = Path(run_dir) / CURVE
    packed = plain.with_name(CURVE + ".gz")
    return packed if not plain.exists() and packed.is_file() else plain


def curve_pruned(run_dir: Path) -> bool:
    """True if the run's curve was removed on purpose (a ``curve.pruned`` marker and no curve)."""
    return (Path(run_dir) / PRUNED).is_file() and not curve_path(run_dir).exists()


def _unpacker(path: Path) -> Callable[[bytes], bytes]:
    return gzip.decompress if path.suffix == ".gz" else bytes


def curve_bytes(run_dir: Path) -> bytes:
    """The stored curve's CSV bytes (plain or gzip-packed); ``DamagedRunError`` if missing or damaged."""
    path = curve_path(run_dir)
    return read_record_file(path, _unpacker(path))


def read_curve(run_dir: Path) -> pd.DataFrame:
    """The stored curve as a table; ``DamagedRunError`` if missing or unreadable."""
    path = curve_path(run_dir)
    unpack = _unpacker(path)
    return read_record_file(path, lambda data: pd.read_csv(io.BytesIO(unpack(data))))
