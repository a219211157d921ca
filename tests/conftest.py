"""Shared fixtures: pba-bench installed from its wheel into a fresh venv, built once per session."""

import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def wheel_venv(tmp_path_factory) -> Path:
    """A fresh venv with pba-bench ``pip install``-ed from a wheel built from this checkout: its folder.

    The wheel is installed without its dependencies, which the venv sees from this environment
    through a ``.pth`` line (a path line adds the folder to ``sys.path`` without running that
    folder's own ``.pth`` files, so an editable install of this checkout there stays invisible).
    """
    tmp = tmp_path_factory.mktemp("wheel")
    # No PYTHONPATH: a source tree on it (with its build's egg-info) would make pip skip the install.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    subprocess.run([sys.executable, "-m", "build", "--wheel", "--no-isolation", "-o", str(tmp / "dist"), str(ROOT)],
                   check=True, capture_output=True, timeout=300)
    wheel = next((tmp / "dist").glob("*.whl"))
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True, timeout=300, env=env)
    python = venv / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          check=True, capture_output=True, text=True, env=env).stdout.strip()
    deps = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (Path(site) / "_pba_bench_test_deps.pth").write_text("\n".join(sorted(deps)) + "\n")
    subprocess.run([str(python), "-m", "pip", "install", "--no-deps", "--no-index", "-q", str(wheel)], check=True,
                   capture_output=True, timeout=300, env=env)
    return venv
