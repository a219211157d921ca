"""Runs on disk -> one table of runs and their curves. Reads files only, never trains."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from pba_bench import build, files, packed
from pba_bench.config import plain
from pba_bench.errors import DamagedRunError, NoRunsError, SummaryMismatchError
from pba_bench.sweep import NON_RESULT_KEYS, check_against_curve, check_summary, flatten

# Keys that never define a group: the seed is what a group aggregates over.
NON_GROUP_KEYS = ("seed", *NON_RESULT_KEYS)


@dataclass
class Collection:
    """Complete training runs: ``runs`` (one row per run: config keys + summary), their curves and,
    where a run has one, its ``diagnostics.csv`` (not part of a record: committed runs have none)."""

    runs: pd.DataFrame
    curves: dict[str, pd.DataFrame]
    problems: list[str] = field(default_factory=list)
    diagnostics: dict[str, pd.DataFrame] = field(default_factory=dict)


def group_keys(runs: pd.DataFrame) -> list[str]:
    """The resolved config keys that vary across ``runs`` (one env's runs), except the seed.

    A key that the keys before it already determine is left out (``scheme.potential`` follows
    from ``scheme.name`` unless someone swept two potentials for one scheme).
    """
    # Under a step budget a run's episode count is a result (how many ended), not part of its config.
    budgeted = "max_env_steps" in runs and runs["max_env_steps"].notna().any()
    config_cols = [c for c in runs.columns if c.split(".")[0] in {"env", "scheme", "algo"} or c == "max_env_steps"
                   or (c == "episodes" and not budgeted)]
    text = runs[config_cols].astype(str)
    keys: list[str] = []
    for c in config_cols:
        if c in NON_GROUP_KEYS or text[c].nunique(dropna=False) <= 1:
            continue
        if keys and text.groupby(keys, dropna=False)[c].nunique(dropna=False).max() == 1:
            continue
        keys.append(c)
    return keys


RECORD_FILES = (files.SUMMARY, files.CONFIG, files.CURVE, files.CURVE + ".gz")


def run_dirs(top: Path) -> list[Path]:
    """Every folder under ``top`` holding a file of a run record (Hydra's ``.hydra/`` and the
    sweeper's ``.batches/`` aside), sorted."""
    found = {p.parent for name in RECORD_FILES for p in top.rglob(name)}
    return sorted(d for d in found if not any(part.startswith(".") for part in d.relative_to(top).parts))


def collect(dirs: list[Path], seeds: tuple[int, int] | None = None) -> Collection:
    """Every complete training run (a folder with ``summary.json`` and ``config.yaml``) under ``dirs``,
    the runs of packed studies (``runs.zip``) among them or below them included.

    Unreadable files are skipped and named in ``problems``; a run whose ``curve.csv`` is corrupt
    keeps its summary row but has no curve. ``seeds=(lo, hi)`` keeps only runs with lo <= seed <= hi.
    Raises ``NoRunsError`` if nothing is left.
    """
    rows, curves, problems, diagnostics = [], {}, [], {}
    versions: dict[str, set] = {}  # algo -> numerics versions seen
    counted: set[Path] = set()  # each run once, however many of ``dirs`` hold it (S S, S S/run, a a/b)
    for top in dirs:
        try:
            with packed.readable(top) as folder:  # a packed study reads as the folders it holds
                if not folder.is_dir():
                    problems.append(f"{top}: no such folder")
                    continue
                _collect_folder(Path(top), folder, rows, curves, problems, versions, seeds, diagnostics, counted)
                # and so do the packed studies below a folder of studies (on disk: no archive nests in another)
                for archive in sorted(Path(folder).rglob(packed.ARCHIVE)) if Path(folder) == Path(top) else ():
                    try:
                        with packed.readable(archive.parent) as study:
                            _collect_folder(archive.parent, study, rows, curves, problems, versions, seeds,
                                            diagnostics, counted)
                    except DamagedRunError as exc:  # one bad archive: name it, report the rest
                        problems.append(f"{exc}; its runs are left out")
        except DamagedRunError as exc:
            problems.append(f"{exc}; its runs are left out")
    for algo, seen in sorted(versions.items()):
        if len(seen) > 1:
            problems.append(f"runs of algo={algo} were computed with numerics versions {sorted(seen)}: "
                            "numbers from different versions are not comparable run for run")
    if not rows:
        where = ", ".join(str(d) for d in dirs)
        raise NoRunsError(f"no complete training runs (folders with summary.json and config.yaml) under {where}"
                          + (f" ({problems[0]})" if problems else ""))
    return Collection(runs=pd.DataFrame(rows), curves=curves, problems=problems, diagnostics=diagnostics)


def _collect_folder(top: Path, folder: Path, rows: list, curves: dict, problems: list, versions: dict,
                    seeds: tuple[int, int] | None, diagnostics: dict, seen: set[Path]) -> None:
    """``collect``'s work on one folder of runs (``folder``: ``top`` itself, or its unpacked copy),
    naming each run by its place under ``top``; a run in ``seen`` (by its real path) is skipped."""
    for run_dir in run_dirs(folder):
        name = top / run_dir.relative_to(folder)
        identity = Path(os.path.realpath(top)) / run_dir.relative_to(folder)
        if identity in seen:
            continue
        seen.add(identity)
        try:
            summary = files.read_summary(run_dir)
            config, record = build.read_recorded_data(run_dir / files.CONFIG)
        except DamagedRunError as exc:  # user data: name it, keep going
            unfinished = " (not finished, or damaged)" if str(exc) == f"{files.SUMMARY} missing" else ""
            problems.append(f"{name}: {exc}{unfinished}; skipped")
            continue
        if config.get("task", "train") != "train":
            continue
        try:
            check_summary(summary, plain(config))
        except DamagedRunError as exc:
            problems.append(f"{name}: {exc}; skipped")
            continue
        if seeds is not None and not seeds[0] <= int(config.get("seed", -1)) <= seeds[1]:
            continue
        versions.setdefault(config["algo"]["name"], set()).add(record["numerics_version"])
        key = str(name)
        row = {"run": key, **flatten(config), **flatten(summary)}
        if files.curve_pruned(run_dir):  # removed on purpose: the summary row is all there is
            rows.append(row)
            continue
        try:
            curve = files.read_curve(run_dir)
            if "env_return" not in curve or len(curve) != summary.get("episodes") or \
                    not np.isfinite(curve["env_return"].to_numpy(float)).all():
                raise DamagedRunError(f"{files.CURVE} has the wrong columns or length")
            if record.get("config_sha256"):  # a versioned record; before versioning nothing was checksummed
                check_against_curve(summary, curve, plain(config))
            curves[key] = curve
        except SummaryMismatchError as exc:  # the summary says other than its curve: trust neither
            problems.append(f"{name}: {exc}; skipped")
            continue
        except (DamagedRunError, ValueError, TypeError) as exc:
            problems.append(f"{name}: {exc}; its summary is used, its curve is not")
        if (run_dir / files.DIAGNOSTICS).is_file():
            try:
                diagnostics[key] = pd.read_csv(run_dir / files.DIAGNOSTICS)
            except (ValueError, OSError) as exc:
                problems.append(f"{name}: {files.DIAGNOSTICS} unreadable ({type(exc).__name__}); left out")
        rows.append(row)
