"""A study stored as one archive: its run folders in ``runs.zip``, beside its report and MANIFEST.

Committed studies of thousands of runs are kept packed (``scripts/write_manifest.py --pack``):
every file below the study folder's subfolders (each run's record, ``.hydra/``, the sweeper's
``.batches/``) goes into ``runs.zip`` under its path relative to the study, in sorted order with
fixed timestamps and modes, so the same runs always give the same archive bytes; the study's own
top-level files (reports, MANIFEST) stay as they are. Readers see a packed study, or a run inside
one, as the folder it was (``readable``); a sweep that resumes into one unpacks it first
(``unpack``), and packing it again gives the same archive.

While an archive exists it is the whole truth: ``unpack`` removes it only after every file is
out, and a reader prefers it to folders an interrupted unpack may have left half-written.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import stat
import tempfile
import zipfile
import zlib
from collections.abc import Iterator
from pathlib import Path, PurePosixPath

from pba_bench.errors import DamagedRunError

ARCHIVE = "runs.zip"
_FIXED_TIME = (1980, 1, 1, 0, 0, 0)  # zip's earliest date: no file's mtime gets into the bytes


def archive_for(path: Path) -> tuple[Path, PurePosixPath] | None:
    """(the archive, ``path``'s place inside it) if ``path`` is a packed study or a run inside one, else None.

    Only a study's own archive counts: ``path/runs.zip`` itself, or, for a path that is not a folder
    on disk, the nearest folder above it whose ``runs.zip`` holds files under it. A ``runs.zip`` in
    a parent of a folder that exists is someone else's file, never read for it nor unpacked over it.
    """
    path = Path(path).absolute()
    if (path / ARCHIVE).is_file():
        return path / ARCHIVE, PurePosixPath(".")
    if path.exists():
        return None
    for study in path.parents:
        archive = study / ARCHIVE
        if archive.is_file():
            inside = PurePosixPath(path.relative_to(study).as_posix())
            zf, members = _members(archive, inside)
            zf.close()
            return (archive, inside) if members else None
    return None


def _is_link(member: zipfile.ZipInfo) -> bool:
    return stat.S_ISLNK(member.external_attr >> 16)


def _members(archive: Path, inside: PurePosixPath) -> tuple[zipfile.ZipFile, list[zipfile.ZipInfo]]:
    """The open archive and its members at or below ``inside``; ``DamagedRunError`` if unreadable or
    a member could land outside the study (an absolute name, ``..``, a symbolic link)."""
    try:
        zf = zipfile.ZipFile(archive)
    except (OSError, zipfile.BadZipFile, EOFError) as exc:
        raise DamagedRunError(f"{archive} unreadable ({type(exc).__name__}: {exc})") from None
    prefix = "" if str(inside) == "." else f"{inside}/"
    members = [m for m in zf.infolist() if m.filename.startswith(prefix) and not m.is_dir()]
    for m in members:
        name = PurePosixPath(m.filename)
        if name.is_absolute() or ".." in name.parts or _is_link(m):
            zf.close()
            raise DamagedRunError(f"{archive} holds {m.filename}{' (a symbolic link)' if _is_link(m) else ''}, "
                                  "which could write outside its study: not a pba-bench archive, refused")
    return zf, members


def _write_member(zf: zipfile.ZipFile, member: zipfile.ZipInfo, target: Path, archive: Path) -> None:
    """One member's bytes into ``target`` (never through a symbolic link), its CRC checked."""
    target.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW, 0o644)
        with zf.open(member) as src, os.fdopen(fd, "wb") as out:
            shutil.copyfileobj(src, out)  # zipfile checks the CRC as the last bytes are read
    except (zipfile.BadZipFile, zlib.error, EOFError) as exc:
        raise DamagedRunError(f"{archive} is damaged: member {member.filename} ({type(exc).__name__}: {exc})") from None


def extract(archive: Path, dest: Path, inside: PurePosixPath = PurePosixPath(".")) -> int:
    """Write the archive's files at or below ``inside`` under ``dest``, at their paths relative to
    ``inside``; their number. ``DamagedRunError`` naming the archive and member if one is damaged
    (what was written before it stays: extract into a fresh folder, as ``unpack`` does)."""
    zf, members = _members(archive, inside)
    dest = Path(dest)
    with zf:
        for m in members:
            _write_member(zf, m, dest / PurePosixPath(m.filename).relative_to(inside), archive)
    return len(members)


def pack(study: Path) -> int:
    """Move every file below ``study``'s subfolders into ``study/runs.zip`` (written to a temp file,
    then renamed) and remove those subfolders; the number of files in the archive. A study that
    is already packed is unpacked first, so that runs added since join it."""
    study = Path(study)
    if (study / ARCHIVE).is_file():
        unpack(study)
    files = sorted((p for p in study.rglob("*") if p.is_file() and p.parent != study),
                   key=lambda p: p.relative_to(study).as_posix())
    tmp = study / f".{ARCHIVE}.{os.getpid()}.tmp"
    try:
        with zipfile.ZipFile(tmp, "w") as zf:
            for path in files:
                info = zipfile.ZipInfo(path.relative_to(study).as_posix(), date_time=_FIXED_TIME)
                info.compress_type, info.create_system, info.external_attr = zipfile.ZIP_DEFLATED, 3, 0o644 << 16
                zf.writestr(info, path.read_bytes(), compresslevel=9)
        os.replace(tmp, study / ARCHIVE)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    for sub in [p for p in study.iterdir() if p.is_dir()]:
        shutil.rmtree(sub)
    return len(files)


def unpack(study: Path) -> int:
    """Extract ``study/runs.zip`` into ``study``, then remove it; the number of files. Every member is
    first written and CRC-checked in a staging folder inside the study, then moved into place, so a
    damaged archive changes nothing (``DamagedRunError`` naming the member) and an interrupted unpack
    leaves the archive, which readers prefer, and no half-written file. Not packed: left alone (0)."""
    study = Path(study)
    archive = study / ARCHIVE
    if not archive.is_file():
        return 0
    for stale in study.glob(".unpacking.*"):  # a killed unpack's: the archive is still the truth
        shutil.rmtree(stale, ignore_errors=True)
    staging = study / f".unpacking.{os.getpid()}"
    try:
        n = extract(archive, staging)
        for path in sorted(p for p in staging.rglob("*") if p.is_file()):
            target = study / path.relative_to(staging)
            target.parent.mkdir(parents=True, exist_ok=True)
            if target.is_symlink():
                target.unlink()
            os.replace(path, target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    archive.unlink()
    return n


def unpack_own(study: Path) -> int | None:
    """Unpack ``study``'s own archive (``study/runs.zip``) to resume into it: the files unpacked, or
    None if it has none. An archive in a folder above it is never touched."""
    if not (Path(study) / ARCHIVE).is_file():
        return None
    return unpack(study)


@contextlib.contextmanager
def readable(path: Path) -> Iterator[Path]:
    """``path`` as a folder to read: itself, or, for a packed study or a run inside one, its files
    extracted into a temporary folder that is removed afterwards."""
    path = Path(path)
    found = archive_for(path)
    if found is None:
        yield path
        return
    archive, inside = found
    with tempfile.TemporaryDirectory(prefix="pba-bench-packed-") as tmp:
        folder = Path(tmp) / (path.name or "study")  # the folder's own name, as readers may print it
        extract(archive, folder, inside)  # nothing there: the folder does not exist, as on disk
        yield folder


def subfolders(path: Path) -> list[str]:
    """The names of ``path``'s immediate subfolders, on disk or inside the packed study it is or lies in, sorted."""
    found = archive_for(path)
    if found is None:
        return sorted(p.name for p in Path(path).iterdir() if p.is_dir())
    archive, inside = found
    zf, members = _members(archive, inside)
    with zf:
        names = {PurePosixPath(m.filename).relative_to(inside).parts for m in members}
    return sorted({parts[0] for parts in names if len(parts) > 1})


def copy(src: Path, dest: Path) -> None:
    """Copy the study or run folder ``src`` to ``dest``, unpacked, whether or not ``src`` is packed."""
    found = archive_for(src)
    if found is None or str(found[1]) == ".":
        shutil.copytree(src, dest)  # a packed study itself: its report, MANIFEST and archive
        unpack(Path(dest))
        return
    extract(found[0], Path(dest), found[1])
