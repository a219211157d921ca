"""``pba-bench-report DIR... [--out OUT]``: the sweep report for any folders of runs, merged."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

from pba_bench import console, packed
from pba_bench.report import NoRunsError, report


def folders_command(prog: str, doc: str, write: Callable[[list[Path], Path], list[Path]],
                    argv: list[str] | None = None) -> None:
    """A report's command ``prog DIR... --out OUT``: ``write(dirs, out)`` over folders of runs,
    printing each path it wrote (the advice table, the aggregate across tasks)."""
    parser = argparse.ArgumentParser(prog=prog, description=doc.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    with console.commands(prog):
        missing_folders(args.dirs)
        written = write(args.dirs, args.out)
    for path in written:
        print(path)


def missing_folders(dirs: list[Path]) -> None:
    """``NoRunsError`` naming the folders that are neither on disk nor in a packed study."""
    missing = [str(d) for d in dirs if not Path(d).exists() and packed.archive_for(Path(d)) is None]
    if missing:
        raise NoRunsError(f"no such folder: {', '.join(missing)}")


def main(argv: list[str] | None = None) -> None:
    """Report every complete run under the given folders into ``--out`` (default: the first folder)."""
    parser = argparse.ArgumentParser(prog="pba-bench-report", description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path, help="folders of runs (searched recursively)")
    parser.add_argument("--out", type=Path, help="where to write the report (default: the first folder)")
    parser.add_argument("--seeds", metavar="A-B", help="only runs with A <= seed <= B (e.g. 0-9)")
    args = parser.parse_args(argv)
    seeds = None
    if args.seeds:
        lo, sep, hi = args.seeds.partition("-")
        if not (sep and lo.isdigit() and hi.isdigit() and int(lo) <= int(hi)):
            parser.error(f"--seeds={args.seeds} is not allowed: a range A-B of integers with A <= B")
        seeds = (int(lo), int(hi))
    with console.commands("pba-bench-report"):
        missing_folders(args.dirs)
        out = report(args.dirs, args.out or args.dirs[0], seeds)
    for problem in out["problems"]:
        print(f"pba-bench-report: note: {problem}", file=sys.stderr)
    print(f"pba-bench-report: {out['runs']} runs -> " + ", ".join(str(p) for p in out["outputs"]))


if __name__ == "__main__":
    main()
