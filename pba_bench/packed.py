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
import tempfile
import zipfile
from collections.abc import Iterator
from pathlib import Path, PurePosixPath

from pba_bench.errors import DamagedRunError

ARCHIVE = "runs.zip"
_FIXED_TIME = (1980, 1, 1, 0, 0, 0)  # zip's earliest date: no file's mtime gets into the bytes


def archive_for(path: Path) -> tuple[Path, PurePosixPath] | None:
    """(the archive, ``path``'s place inside it) if ``path`` is a packed study or lies inside one, else None."""
    path = Path(path).absolute()
    for study in (path, *path.parents):
        archive = study / ARCHIVE
        if archive.is_file():
            return archive, PurePosixPath(path.relative_to(study).as_posix())
    return None


def _members(archive: Path, inside: PurePosixPath) -> tuple[zipfile.ZipFile, list[zipfile.ZipInfo]]:
    """The open archive and its members at or below ``inside``; ``DamagedRunError`` if unreadable or
    a member would land outside the study."""
    try:
        zf = zipfile.ZipFile(archive)
    except (OSError, zipfile.BadZipFile) as exc:
        raise DamagedRunError(f"{archive} unreadable ({type(exc).__name__})") from None
    prefix = "" if str(inside) == "." else f"{inside}/"
    members = [m for m in zf.infolist() if m.filename.startswith(prefix) and not m.is_dir()]
    for m in members:
        name = PurePosixPath(m.filename)
        if name.is_absolute() or ".." in name.parts:
            zf.close()
            raise DamagedRunError(f"{archive} holds {m.filename}, outside its study")
    return zf, members


def extract(archive: Path, dest: Path, inside: PurePosixPath = PurePosixPath(".")) -> int:
    """Write the archive's files at or below ``inside`` under ``dest``, at their paths relative to
    ``inside``; their number."""
    zf, members = _members(archive, inside)
    with zf:
        for m in members:
            target = Path(dest) / PurePosixPath(m.filename).relative_to(inside)
            target.parent.mkdir(parents=True, exist_ok=True)
            with zf.open(m) as src, open(target, "wb") as out:
                shutil.copyfileobj(src, out)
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
    """Extract ``study/runs.zip`` into ``study`` (overwriting what an interrupted unpack left), then
    remove it; the number of files. A study that is not packed is left alone (0)."""
    archive = Path(study) / ARCHIVE
    if not archive.is_file():
        return 0
    n = extract(archive, Path(study))
    archive.unlink()
    return n


def unpack_around(path: Path) -> tuple[Path, int] | None:
    """Unpack the packed study that ``path`` is, or lies inside: (the study, files unpacked), or None."""
    found = archive_for(path)
    if found is None:
        return None
    study = found[0].parent
    return study, unpack(study)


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
