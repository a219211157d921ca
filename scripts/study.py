"""One sweep of a committed study, as the study scripts run it (``scripts/authors_code*.py``)."""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

from pba_bench import packed

ROOT = Path(__file__).resolve().parents[1]


def sweep(out: Path, overrides: list[str], subdir: str | None, check_resume: bool) -> None:
    """One resumable ``pba-bench -m`` multirun into ``out`` on both cores (``subdir``: a
    ``hydra.sweep.subdir=`` override, None for Hydra's folder names). With ``check_resume``, a
    resume on a copy (a packed sweep comes out of its archive) that must print "launching 0"."""
    extra = [subdir] if subdir else []
    if check_resume:
        with tempfile.TemporaryDirectory() as tmp:
            copy = Path(tmp) / out.name
            packed.copy(out, copy)
            cmd = ["pba-bench", "-m", *overrides, *extra, f"hydra.sweep.dir={copy}"]
            text = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True).stdout
        line = next((t for t in text.splitlines() if "already complete" in t), "no resume line")
        print(f"== {out.relative_to(ROOT) if out.is_relative_to(ROOT) else out}: {line}", flush=True)
        if not line.endswith("launching 0"):
            raise SystemExit(f"{out} does not resume as complete")
        return
    cmd = ["pba-bench", "-m", "hydra/launcher=parallel", *overrides, *extra, f"hydra.sweep.dir={out}"]
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
