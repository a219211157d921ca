"""``pba-bench-rerun RUN_DIR...``: retrain committed runs from their recorded configs and check
that each new ``curve.csv`` matches the stored one bit for bit (on the same platform)."""

from __future__ import annotations

import argparse
import gzip
import hashlib
import sys
import tempfile
from pathlib import Path

from omegaconf import OmegaConf

from pba_bench import config as config_mod
from pba_bench import files, runner


def stored_curve(run_dir: Path) -> bytes | None:
    """The stored curve's bytes (``curve.csv`` or its gzip-packed ``curve.csv.gz``), or None."""
    plain = run_dir / files.CURVE
    if plain.is_file():
        return plain.read_bytes()
    packed = plain.with_name(files.CURVE + ".gz")
    return gzip.decompress(packed.read_bytes()) if packed.is_file() else None


def rerun(run_dir: Path) -> tuple[bool, str]:
    """Retrain ``run_dir`` from its ``config.yaml`` in a temp folder; (match, one-line message)."""
    config_path = run_dir / files.CONFIG
    if not config_path.is_file():
        return False, f"{run_dir}: no config.yaml to rerun from"
    expected = stored_curve(run_dir)
    if expected is None:
        return False, f"{run_dir}: no curve.csv to compare with"
    cfg = config_mod.upgrade_recorded(OmegaConf.load(config_path))
    with tempfile.TemporaryDirectory() as tmp:
        runner.run(cfg, Path(tmp))
        got = (Path(tmp) / files.CURVE).read_bytes()
    digest = hashlib.sha256(got).hexdigest()[:16]
    if got == expected:
        return True, f"{run_dir}: curve.csv matches bit for bit (sha256 {digest}...)"
    return False, f"{run_dir}: curve.csv DIFFERS from the stored one (new sha256 {digest}...)"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="pba-bench-rerun", description=__doc__.splitlines()[0])
    parser.add_argument("run_dirs", nargs="+", type=Path)
    args = parser.parse_args(argv)
    ok = True
    for run_dir in args.run_dirs:
        try:
            match, message = rerun(run_dir)
        except Exception as exc:  # a user's folder: say what failed, keep going
            match, message = False, f"{run_dir}: cannot rerun ({type(exc).__name__}: {exc})"
        ok &= match
        print(message)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
