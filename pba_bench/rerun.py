"""``pba-bench-rerun RUN_DIR... [--episodes K]``: retrain recorded runs from their ``config.yaml``
and check that the new results match the stored ones bit for bit (on the same platform).

A training run compares ``curve.csv`` (or its gzip-packed ``curve.csv.gz``); with ``--episodes K``
only the first K episodes are retrained and compared with the stored curve's first K rows (a
run's early episodes never depend on how many follow). A whole rerun of a run with evaluation
episodes compares its ``eval.csv`` too. An experiment run (``experiment=...``),
or a run whose curve was pruned from committed results, compares its ``summary.json`` without
the timing.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

from pba_bench import build, files, runner
from pba_bench.errors import PbaBenchError


def _first_rows(csv: bytes, k: int) -> bytes:
    """The header and the first ``k`` data rows of a CSV text."""
    return b"".join(csv.splitlines(keepends=True)[:k + 1])


def _without_timing(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k != "timing"}


def rerun(run_dir: Path, episodes: int | None = None) -> tuple[bool, str]:
    """Retrain ``run_dir`` from its ``config.yaml`` in a temp folder; (match, one-line message).

    ``episodes``: retrain only that many and compare the stored curve's first rows. A damaged
    record raises ``DamagedRunError`` naming the file (before any training).
    """
    cfg, _ = build.read_recorded(run_dir / files.CONFIG)
    if cfg.task != "train" or files.curve_pruned(run_dir):  # nothing but the summary to compare
        stored = files.read_summary(run_dir)
        with tempfile.TemporaryDirectory() as tmp:
            got = runner.run(cfg, Path(tmp))
        if _without_timing(json.loads(json.dumps(got))) == _without_timing(stored):
            return True, f"{run_dir}: summary.json matches (timing aside)"
        return False, f"{run_dir}: summary.json DIFFERS from the stored one"
    expected = files.curve_bytes(run_dir)
    if episodes is not None:
        cfg.episodes = min(episodes, int(cfg.episodes))
        expected = _first_rows(expected, int(cfg.episodes))
    stored_eval = run_dir / files.EVAL
    compare_eval = episodes is None and stored_eval.is_file()  # evaluation points depend on the budget
    with tempfile.TemporaryDirectory() as tmp:
        runner.run(cfg, Path(tmp))
        got = (Path(tmp) / files.CURVE).read_bytes()
        eval_matches = not compare_eval or (Path(tmp) / files.EVAL).read_bytes() == stored_eval.read_bytes()
    digest = hashlib.sha256(got).hexdigest()[:16]
    what = "curve.csv" if episodes is None else f"curve.csv (first {cfg.episodes} episodes)"
    if compare_eval:
        what += " and eval.csv"
    verb = ("match", "DIFFER from the stored ones") if compare_eval else ("matches", "DIFFERS from the stored one")
    if got == expected and eval_matches:
        return True, f"{run_dir}: {what} {verb[0]} bit for bit (curve sha256 {digest}...)"
    return False, f"{run_dir}: {what} {verb[1]} (new curve sha256 {digest}...)"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="pba-bench-rerun", description=__doc__.splitlines()[0])
    parser.add_argument("run_dirs", nargs="+", type=Path)
    parser.add_argument("--episodes", type=int, metavar="K",
                        help="retrain only the first K episodes and compare those rows")
    args = parser.parse_args(argv)
    if args.episodes is not None and args.episodes < 1:
        parser.error(f"--episodes={args.episodes} is not allowed: an integer >= 1")
    ok = True
    for run_dir in args.run_dirs:
        try:
            match, message = rerun(run_dir, args.episodes)
        except PbaBenchError as exc:  # a damaged record, a config this code rejects: one line, go on
            match, message = False, f"{run_dir}: cannot rerun: {exc}"
        except Exception as exc:  # anything else in a user's folder: say what failed, keep going
            match, message = False, f"{run_dir}: cannot rerun ({type(exc).__name__}: {exc})"
        ok &= match
        print(message)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
