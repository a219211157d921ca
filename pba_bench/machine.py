"""The machine a result is computed on, as run records and MANIFESTs name it."""

from __future__ import annotations

import platform
from pathlib import Path


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``), else the platform's processor, else ``unknown``."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def manifest_cpu(path: Path) -> str | None:
    """The CPU model in the ``machine:`` line of the nearest MANIFEST at or above ``path`` (the
    studies' record of where they ran), or None."""
    for folder in (Path(path).resolve(), *Path(path).resolve().parents):
        manifest = folder / "MANIFEST"
        if manifest.is_file():
            for line in manifest.read_text().splitlines():
                if line.startswith("machine:"):  # machine: x86_64, <cpu model>, 2 cores, ...
                    parts = line.split(":", 1)[1].split(", ")
                    return parts[1].strip() if len(parts) > 1 else None
            return None
    return None
