"""``pba-bench-rerun RUN_DIR... [--episodes K]``: retrain recorded runs from their ``config.yaml``
and check that the new results match the stored ones as far as each kind of result promises.

What a run promises (its algo's ``AlgoSpec.reproducible_on``): a tabular, soft-Q or ``ac_nn`` run, the same
bytes on every x86-64 CPU; an SB3 run, the same bytes on the CPU model that made it (its record's
``cpu``, or for runs recorded before that, its study's MANIFEST) and on another CPU a retrain with
the stored columns and number of episodes, the reason printed; an experiment's summary, its
floats within ``build.EXACT_RTOL`` (exact analyses solve linear systems with the machine's BLAS).

A training run compares ``curve.csv`` (or its gzip-packed ``curve.csv.gz``); with ``--episodes K``
only the first K episodes are retrained and compared with the stored curve's first K rows (a
run's early episodes never depend on how many follow; a learner whose spec says otherwise,
``prefix_reruns=False``, is refused that in one line). A whole rerun of a run with evaluation
episodes compares its ``eval.csv`` too. An experiment run (``experiment=...``),
or a run whose curve was pruned from committed results, compares its ``summary.json`` without
the timing.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
import tempfile
from pathlib import Path

from pba_bench import build, console, files, machine, packed, runner
from pba_bench.errors import PbaBenchError
from pba_bench.trainers import registry as algos


def _first_rows(csv: bytes, k: int) -> bytes:
    """The header and the first ``k`` data rows of a CSV text."""
    return b"".join(csv.splitlines(keepends=True)[:k + 1])


def _without_timing(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in ("timing", files.SUMMARY_DIGEST)}


def _summary_differs(stored: dict, got: dict) -> list[str]:
    """The keys of the stored summary whose value a retrain does not give again (timing and the
    checksum aside; keys a later version adds are not in an older summary, so not compared)."""
    got = json.loads(json.dumps(got))
    return sorted(k for k, v in _without_timing(stored).items() if k in got and not agree(v, got[k]))


def agree(a, b, rtol: float = 0.0, atol: float = 0.0) -> bool:
    """``a == b`` for JSON data, floats within ``rtol`` (relative) or ``atol`` (absolute)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(agree(a[k], b[k], rtol, atol) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(agree(x, y, rtol, atol) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, (int, float)) and not isinstance(b, bool):
        return a == b or math.isclose(a, b, rel_tol=rtol, abs_tol=atol)
    return type(a) is type(b) and a == b


def made_on(run_dir: Path, record: dict) -> str | None:
    """The CPU model a run was computed on: its record's ``cpu``, else its study's MANIFEST."""
    return record.get("cpu") or machine.manifest_cpu(run_dir)


def rerun(run_dir: Path, episodes: int | None = None) -> tuple[bool, str]:
    """Retrain ``run_dir`` (a folder, or a run inside a packed study) from its ``config.yaml`` in a
    temp folder; (match, one-line message).

    ``episodes``: retrain only that many and compare the stored curve's first rows. A damaged
    record raises ``DamagedRunError`` naming the file (before any training).
    """
    with packed.readable(run_dir) as folder:
        if not folder.is_dir():
            return False, f"{run_dir}: no such run folder, on disk or in a packed study ({packed.ARCHIVE})"
        return _rerun(Path(run_dir), folder, episodes)


def _rerun(run_dir: Path, folder: Path, episodes: int | None) -> tuple[bool, str]:
    """``rerun`` of the run stored in ``folder`` (``run_dir`` itself or its unpacked copy)."""
    cfg, record = build.read_recorded(folder / files.CONFIG)
    if cfg.task != "train" or files.curve_pruned(folder):  # nothing but the summary to compare
        stored = files.read_summary(folder)
        with tempfile.TemporaryDirectory() as tmp:
            got = runner.run(cfg, Path(tmp))
        exact = cfg.task != "train"  # an experiment: its floats within the stated tolerance
        tol = (build.EXACT_RTOL, build.EXACT_ATOL) if exact else (0.0, 0.0)
        if agree(_without_timing(json.loads(json.dumps(got))), _without_timing(stored), *tol):
            within = f"floats within {build.EXACT_RTOL:g} relative" if exact else "bit for bit"
            return True, f"{run_dir}: summary.json matches ({within}, timing aside)"
        return False, f"{run_dir}: summary.json DIFFERS from the stored one"
    stored_summary = files.read_summary(folder)  # damaged or edited: named before any training
    algo = algos.spec(cfg.algo.name)
    if episodes is not None and episodes < int(cfg.episodes) and not algo.prefix_reruns:
        return False, (f"{run_dir}: --episodes={episodes} is not allowed for algo={algo.name}: its first episodes "
                       "depend on its episode budget (a schedule spans the whole run); rerun it whole")
    if algo.reproducible_on == algos.ITS_CPU:
        made, here = made_on(run_dir, record), machine.cpu_model()
        if made != here:
            return _retrains_like(run_dir, folder, cfg, episodes, made, here)
    expected = files.curve_bytes(folder)
    if episodes is not None:
        cfg.episodes = min(episodes, int(cfg.episodes))
        expected = _first_rows(expected, int(cfg.episodes))
    stored_eval = folder / files.EVAL
    compare_eval = episodes is None and stored_eval.is_file()  # evaluation points depend on the budget
    with tempfile.TemporaryDirectory() as tmp:
        got_summary = runner.run(cfg, Path(tmp))
        got = (Path(tmp) / files.CURVE).read_bytes()
        eval_matches = not compare_eval or (Path(tmp) / files.EVAL).read_bytes() == stored_eval.read_bytes()
    if episodes is None:  # the stored summary must be what the retrain gives, not just the curve
        differs = _summary_differs(stored_summary, got_summary)
        if differs:
            return False, f"{run_dir}: summary.json DIFFERS from what the retrain gives ({', '.join(differs)})"
    digest = hashlib.sha256(got).hexdigest()[:16]
    what = "curve.csv" if episodes is None else f"curve.csv (first {cfg.episodes} episodes)"
    if compare_eval:
        what += " and eval.csv"
    verb = ("match", "DIFFER from the stored ones") if compare_eval else ("matches", "DIFFERS from the stored one")
    if got == expected and eval_matches:
        return True, f"{run_dir}: {what} {verb[0]} bit for bit (curve sha256 {digest}...)"
    return False, f"{run_dir}: {what} {verb[1]} (new curve sha256 {digest}...)"


def _retrains_like(run_dir: Path, folder: Path, cfg, episodes: int | None, made: str | None,
                   here: str) -> tuple[bool, str]:
    """What can be checked of a run whose bytes are promised on its own CPU only: it retrains,
    with the stored curve's columns and (first) episodes."""
    stored = files.read_curve(folder)
    cfg.episodes = min(episodes or int(cfg.episodes), int(cfg.episodes))
    with tempfile.TemporaryDirectory() as tmp:
        runner.run(cfg, Path(tmp))
        got = files.read_curve(Path(tmp))
    why = (f"not compared bit for bit: made on {made or 'an unrecorded CPU'}, this is {here}, and algo={cfg.algo.name} "
           "trains in torch float32, whose kernels differ between CPUs")
    if list(got.columns) == list(stored.columns) and len(got) == min(len(stored), int(cfg.episodes)):
        return True, f"{run_dir}: curve.csv {why}; checked instead: it retrains {len(got)} episodes with the stored columns"
    return False, f"{run_dir}: curve.csv DIFFERS in its columns or episodes ({why})"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="pba-bench-rerun", description=__doc__.splitlines()[0])
    parser.add_argument("run_dirs", nargs="+", type=Path)
    parser.add_argument("--episodes", type=int, metavar="K",
                        help="retrain only the first K episodes and compare those rows")
    args = parser.parse_args(argv)
    if args.episodes is not None and args.episodes < 1:
        parser.error(f"--episodes={args.episodes} is not allowed: an integer >= 1")
    console.use_working_folder_modules()
    with console.commands("pba-bench-rerun"):
        sys.exit(0 if _rerun_all(args.run_dirs, args.episodes) else 1)


def _rerun_all(run_dirs: list[Path], episodes: int | None) -> bool:
    """Rerun each folder, printing one line each; whether all matched."""
    ok = True
    for run_dir in run_dirs:
        try:
            match, message = rerun(run_dir, episodes)
        except PbaBenchError as exc:  # a damaged record, a config this code rejects: one line, go on
            match, message = False, f"{run_dir}: cannot rerun: {exc}"
        except Exception as exc:  # anything else in a user's folder: say what failed, keep going
            match, message = False, f"{run_dir}: cannot rerun ({type(exc).__name__}: {exc})"
        ok &= match
        print(message, flush=True)
    return ok


if __name__ == "__main__":
    main()
