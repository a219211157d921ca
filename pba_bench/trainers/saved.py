"""A run's saved policy: the files ``pba-bench-eval`` loads, in the run directory beside its record.

A learner whose ``RunResult.params`` hold its final parameters (tabular tables; ``ac_nn``'s actor
and critic) is saved as ``policy.npz``: one ``.npy`` member per array, in a zip with fixed
timestamps, so that the same parameters always give the same bytes. A learner that saves itself
(SB3: ``model.zip``) returns its files in ``RunResult.saved``. Snapshots (``save_every``) go to
``snapshots/<episode>/`` in the same form. A saved policy is not part of a run's record: a run is
complete without one, and a retrain in place removes the old one first (``remove``).
"""

from __future__ import annotations

import hashlib
import io
import json
import shutil
import zipfile
from pathlib import Path

import numpy as np

from pba_bench import files
from pba_bench.errors import DamagedRunError
from pba_bench.trainers.result import RunResult

POLICY = "policy.npz"
OWN_FILES = ("model.zip", "vecnormalize.npz")  # what a learner that saves itself writes (SB3; its VecNormalize statistics)
SNAPSHOTS = "snapshots"
_FIXED_TIME = (1980, 1, 1, 0, 0, 0)


def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """``numpy.savez`` of ``arrays`` (in key order) with fixed member timestamps: equal arrays, equal bytes."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_STORED) as zf:
        for name, array in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asarray(array), allow_pickle=False)
            zf.writestr(zipfile.ZipInfo(f"{name}.npy", date_time=_FIXED_TIME), member.getvalue())
    return buf.getvalue()


def own_files(content: dict) -> bool:
    """Whether saved-policy content is a learner's own files (values are bytes), not arrays."""
    return bool(content) and all(isinstance(v, bytes) for v in content.values())


def files_of(content: dict) -> dict[str, bytes]:
    """The files of one saved policy: a learner's own (values are bytes) or ``policy.npz`` of arrays."""
    return dict(content) if own_files(content) else {POLICY: npz_bytes(content)}


def as_result(content: dict) -> RunResult:
    """A ``RunResult`` holding saved content where a learner's ``greedy`` / ``sampler`` read it:
    arrays as ``params``, a learner's own files as ``saved``."""
    own = own_files(content)
    return RunResult(curve={}, env_steps=0, params={} if own else content, saved=content if own else None)


def final_content(result) -> dict:
    """What a finished run saves: its learner's own files, else its final parameters (may be empty)."""
    return result.saved or result.params


def remove(run_dir: Path) -> None:
    """Delete a saved policy and its snapshots (before a run is retrained in place)."""
    run_dir = Path(run_dir)
    for name in (POLICY, *OWN_FILES, MARKER):
        (run_dir / name).unlink(missing_ok=True)
    if (run_dir / SNAPSHOTS).is_dir():
        shutil.rmtree(run_dir / SNAPSHOTS)


MARKER = "policy.json"  # whose policy files these are: the run's config checksum and each file's SHA-256


def _marker(content_files: dict[str, bytes], owner: str) -> bytes:
    return (json.dumps({"run_config_sha256": owner, "files": {name: hashlib.sha256(data).hexdigest()
                                                              for name, data in sorted(content_files.items())}},
                       indent=2) + "\n").encode()


def write(run_dir: Path, result, owner: str | None = None) -> list[Path]:
    """Write the final policy and the snapshots of ``result`` atomically, each folder's files with a
    ``policy.json`` marker naming ``owner`` (the run record's ``config_sha256``); the paths written."""
    run_dir = Path(run_dir)
    written = []
    places = [(run_dir, final_content(result))] + [(run_dir / SNAPSHOTS / str(ep), content)
                                                   for ep, content in sorted(result.snapshots.items())]
    for folder, content in places:
        if not content:
            continue
        folder.mkdir(parents=True, exist_ok=True)
        content_files = files_of(content)
        for name, data in content_files.items():
            files.write_atomic(folder / name, data)
            written.append(folder / name)
        if owner is not None:
            files.write_atomic(folder / MARKER, _marker(content_files, owner))
            written.append(folder / MARKER)
    return written


def folder_of(run_dir: Path, snapshot: int | None = None) -> Path:
    """Where a run's final policy (``snapshot`` None) or its snapshot after that many episodes lies."""
    return Path(run_dir) if snapshot is None else Path(run_dir) / SNAPSHOTS / str(snapshot)


def exists(run_dir: Path, snapshot: int | None = None) -> bool:
    """Whether a saved policy is there."""
    folder = folder_of(run_dir, snapshot)
    return any((folder / name).is_file() for name in (POLICY, *OWN_FILES))


def _check_marker(folder: Path, owner: str | None) -> None:
    """``DamagedRunError`` unless the folder's policy files are the ones its marker lists, made by
    the run whose config checksum is ``owner``. Policies saved before markers have none: a run
    recorded before them (``owner`` None) is read as it is."""
    marker = folder / MARKER
    if not marker.is_file():
        if owner is not None:
            raise DamagedRunError(f"{folder}: its saved policy has no {MARKER}: it was not written by this run")
        return
    try:
        data = json.loads(marker.read_bytes())
        listed, made_by = dict(data["files"]), data["run_config_sha256"]
    except (ValueError, KeyError, TypeError):
        raise DamagedRunError(f"{marker} unreadable") from None
    if owner is not None and made_by != owner:
        raise DamagedRunError(f"{folder}: its saved policy was made by another run (another config): refused")
    for name, digest in listed.items():
        path = folder / name
        if not path.is_file() or hashlib.sha256(path.read_bytes()).hexdigest() != digest:
            raise DamagedRunError(f"{path} is not the file this run saved (missing, replaced or damaged)")


def load(run_dir: Path, snapshot: int | None = None, owner: str | None = None) -> dict:
    """The saved content: ``policy.npz``'s arrays by name, or a learner's own files as bytes;
    ``DamagedRunError`` if there is none, it is unreadable, empty, or not the run's own
    (``owner``: the run record's ``config_sha256``, checked against the ``policy.json`` marker)."""
    folder = folder_of(run_dir, snapshot)
    _check_marker(folder, owner)
    own = {name: (folder / name).read_bytes() for name in OWN_FILES if (folder / name).is_file()}
    if own:
        return own
    try:
        with np.load(folder / POLICY, allow_pickle=False) as npz:
            arrays = {k: npz[k] for k in npz.files}
        if not arrays:
            raise DamagedRunError(f"{folder / POLICY} holds no arrays")
        return arrays
    except FileNotFoundError:
        where = f"snapshot {snapshot} in {SNAPSHOTS}/" if snapshot is not None else "saved policy"
        raise DamagedRunError(f"{run_dir}: no {where} ({POLICY} or {', '.join(OWN_FILES)}); train it again "
                              f"with save_policy=true") from None
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise DamagedRunError(f"{folder / POLICY} unreadable ({type(exc).__name__})") from None


def sizes(run_dir: Path) -> dict[str, int]:
    """Bytes of each saved-policy file in a run directory (snapshots not counted)."""
    return {name: (Path(run_dir) / name).stat().st_size for name in (POLICY, *OWN_FILES)
            if (Path(run_dir) / name).is_file()}
