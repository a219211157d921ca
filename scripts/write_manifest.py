"""Write OUT/MANIFEST for a results folder and pack it for committing.

Records the command, git commit, package versions, machine and wall time, and the SHA-256 of
every kept curve.csv (of its uncompressed bytes; curves an earlier run of a resumed script
already packed are listed again). Kept curves are gzipped (fixed mtime, so the
bytes are reproducible: ``pba-bench-report`` and ``pba-bench-rerun`` read either form); curves of
the other sweeps are removed, each leaving a ``curve.pruned`` marker (the run stays complete for a
resumed sweep, and ``pba-bench-rerun`` compares its summary), and so are the sweeps' packing specs
in ``.batches/*.yaml``: the summaries, configs and ``.hydra/`` records stay. ``--pack`` then stores
each named sweep's run folders as one archive (``pba_bench.packed``: ``runs.zip`` beside its report,
the same bytes for the same runs), which the report, ``pba-bench-rerun`` and a resumed sweep read.
"""

from __future__ import annotations

import argparse
import gzip
import hashlib
import importlib.metadata as md
import os
import platform
import subprocess
from pathlib import Path

from pba_bench import files, packed, tensorboard_log
from pba_bench.trainers import saved
from pba_bench.machine import cpu_model

PACKAGES = ("pba-bench", "numpy", "torch", "gymnasium", "hydra-core", "omegaconf", "numba", "scipy",
            "pandas", "matplotlib", "stable-baselines3", "rl_zoo3")


def own(out: Path, pattern: str) -> list[Path]:
    """``out.rglob(pattern)`` without what lies in a nested study (a subfolder with a MANIFEST of its
    own, e.g. outputs/authors_code/mountain_car inside outputs/authors_code): each study lists its own."""
    nested = [m.parent for m in out.rglob("MANIFEST") if m.parent != out]
    return sorted(p for p in out.rglob(pattern) if not any(p.is_relative_to(n) for n in nested))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--wall-s", type=int, required=True)
    parser.add_argument("--command", required=True)
    parser.add_argument("--keep-curves", nargs="*", default=None,
                        help="sweep folders (relative to OUT) whose curve.csv are kept (default: all)")
    parser.add_argument("--keep-policies", action="store_true",
                        help="keep the runs' saved policies, snapshots and TensorBoard events (default: removed)")
    parser.add_argument("--pack", nargs="*", default=[],
                        help="sweep folders (relative to OUT) stored as one archive of their runs (runs.zip)")
    args = parser.parse_args()
    out = args.out
    for archive in own(out, packed.ARCHIVE):  # every run on disk as a folder, to list and prune
        packed.unpack(archive.parent)
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    # Changes to the code, not to the results folder this script is writing (its reports are new).
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", ".",
                            f":(exclude){out.resolve()}"], capture_output=True, text=True).stdout.strip()
    versions = []
    for name in PACKAGES:
        try:
            versions.append(f"  {name}: {md.version(name)}")
        except md.PackageNotFoundError:
            versions.append(f"  {name}: not installed")
    curves = []
    # Curves kept by an earlier run of this script (a resumed reproduction) are listed again.
    gzipped = {gz.with_name("curve.csv"): gz for gz in own(out, "curve.csv.gz")}
    for curve, gz in sorted(gzipped.items()):
        if not curve.exists():
            digest = hashlib.sha256(gzip.decompress(gz.read_bytes())).hexdigest()
            curves.append((curve.relative_to(out), f"  {curve.relative_to(out)}: {digest}"))
    for curve in own(out, "curve.csv"):
        rel = curve.relative_to(out)
        keep = args.keep_curves is None or any(rel.as_posix().startswith(k.rstrip("/") + "/") for k in args.keep_curves)
        if keep:
            data = curve.read_bytes()
            curves.append((rel, f"  {rel}: {hashlib.sha256(data).hexdigest()}"))
            with open(curve.with_name("curve.csv.gz"), "wb") as f:
                f.write(gzip.compress(data, mtime=0))
        else:  # so that a resumed sweep and the report know the curve is gone on purpose
            curve.with_name(files.PRUNED).write_text(files.PRUNED_TEXT)
        curve.unlink()
    for spec in own(out, ".batches/*.yaml"):
        spec.unlink()
    if not args.keep_policies:  # a committed study keeps its records, not its agents (docs/inspecting.md)
        for config in own(out, files.CONFIG):
            saved.remove(config.parent)
            tensorboard_log.remove(config.parent)
    lines = [
        f"command: {args.command}",
        f"git_commit: {commit}{' (with uncommitted changes)' if dirty else ''}",
        f"wall_time_s: {args.wall_s}",
        f"machine: {platform.machine()}, {cpu_model()}, {os.cpu_count()} cores, "
        f"{os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30:.0f} GiB, {platform.platform()}",
        f"python: {platform.python_version()}",
        "packages:", *versions,
        *([f"packed (run folders stored as {packed.ARCHIVE}): {', '.join(args.pack)}"] if args.pack else []),
        "curves (sha256 of each uncompressed curve.csv, stored as curve.csv.gz):", *(line for _, line in sorted(curves)),
    ]
    (out / "MANIFEST").write_text("\n".join(lines) + "\n")
    print(f"{out / 'MANIFEST'}: {len(curves)} curves recorded")
    for study in args.pack:
        print(f"{out / study / packed.ARCHIVE}: {packed.pack(out / study)} files packed")


if __name__ == "__main__":
    main()
