"""The package's shape: imports point down the layers of ARCHITECTURE.md and never form a cycle,
every module imports on its own, every error shares one base, and the Hydra plugin stays light."""

import ast
import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("pba_bench", "hydra_plugins")
HEAVY = ("torch", "numba", "gymnasium", "pandas", "scipy", "matplotlib", "stable_baselines3")

# Layers, top to bottom (ARCHITECTURE.md); an import may only point to its own layer or below.
LAYERS = [
    ("entry", ("pba_bench.cli", "pba_bench.rerun", "pba_bench.evaluate", "pba_bench.sweeper", "pba_bench.report",
               "hydra_plugins")),
    ("run", ("pba_bench.runner", "pba_bench.sweep", "pba_bench.tensorboard_log")),
    ("build", ("pba_bench.build",)),
    ("trainers", ("pba_bench.trainers",)),
    ("envs", ("pba_bench.envs", "pba_bench.paper_potentials", "pba_bench.wrappers", "pba_bench.examples",
              "pba_bench.suite")),
    ("core", ("pba_bench.config", "pba_bench.schemes", "pba_bench.tasks", "pba_bench.potentials", "pba_bench.shaping",
              "pba_bench.exact",
              "pba_bench.metrics", "pba_bench.files", "pba_bench.packed", "pba_bench.machine", "pba_bench.zoo",
              "pba_bench.errors", "pba_bench.console", "pba_bench.lease", "pba_bench.reaper", "pba_bench.literal", "pba_bench.fingerprint",
              "pba_bench")),
]


def modules() -> dict[str, Path]:
    out = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = path.relative_to(ROOT).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


MODULES = modules()


def _owner(name: str) -> str | None:
    """The module of ours that an imported dotted name lives in (None: not ours)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def imports_of(module: str) -> set[str]:
    """Every module of ours that ``module`` imports anywhere in its file (function bodies too)."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[:len(package.split(".")) - node.level + 1] + ([base] if base else []))
            # ``from pkg import sub`` imports the submodule; ``from mod import name``, the module.
            names = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
        else:
            continue
        found |= {o for o in map(_owner, names) if o and o != module}
    return found


GRAPH = {m: imports_of(m) for m in MODULES}


def layer_of(module: str) -> int:
    for rank, (_, prefixes) in enumerate(LAYERS):
        # "pba_bench" is the package's own __init__; any other prefix covers its submodules too.
        if any(module == p or (p != "pba_bench" and module.startswith(p + ".")) for p in prefixes):
            return rank
    raise AssertionError(f"{module} is in no layer of ARCHITECTURE.md: add it to LAYERS")


def test_the_walk_sees_the_imports_it_should():
    # A guard for the tests below: the walk must see top-level and function-local imports.
    assert "pba_bench.errors" in GRAPH["pba_bench.potentials"]
    assert "pba_bench.sweeper" in GRAPH["hydra_plugins.pba_bench_sweeper.pba_sweeper"]  # a local import
    assert "pba_bench.tasks" in GRAPH["pba_bench.runner"]
    assert "pba_bench.trainers.td_control" in GRAPH["pba_bench.trainers.registry"]  # a family's light __init__


def test_no_import_cycle():
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for n in sorted(GRAPH[m]):
            if state.get(n) == 1:
                cycle = path[path.index(n):] + [n] if n in path else [m, n]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if n not in state:
                visit(n, path + [n])
        state[m] = 2

    for m in sorted(GRAPH):
        if m not in state:
            visit(m, [m])


def test_imports_point_down_the_layers():
    upward = [f"{m} ({LAYERS[layer_of(m)][0]}) imports {n} ({LAYERS[layer_of(n)][0]})"
              for m, targets in GRAPH.items() for n in targets if layer_of(n) < layer_of(m)]
    assert not upward, upward


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_each_module_imports_on_its_own():
    procs = {m: subprocess.Popen([sys.executable, "-c", f"import {m}"], cwd=ROOT, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True) for m in MODULES}
    failed = {}
    for m, proc in procs.items():
        _, err = proc.communicate(timeout=300)
        if proc.returncode != 0:
            failed[m] = err.strip().splitlines()[-1]
    assert not failed, failed


def test_every_error_of_ours_derives_from_the_one_base_in_errors():
    import importlib

    from pba_bench import errors

    for m in MODULES:
        module = importlib.import_module(m)
        for name, obj in vars(module).items():
            if inspect.isclass(obj) and issubclass(obj, BaseException) and obj.__module__ == m:
                assert m == "pba_bench.errors", f"{m}.{name}: exceptions live in pba_bench.errors"
                assert issubclass(obj, errors.PbaBenchError), name


def test_the_plugin_module_imports_nothing_heavy():
    code = ("import sys, hydra_plugins.pba_bench_sweeper.pba_sweeper; "
            f"print(sorted({{k.split('.')[0] for k in sys.modules}} & {set(HEAVY) | {'pba_bench'}!r}))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


MINIMAL_APP = '''
import hydra

@hydra.main(version_base="1.3", config_path=None)
def main(cfg):
    print("unrelated app ran with", dict(cfg))

if __name__ == "__main__":
    main()
'''


@pytest.mark.parametrize("install", [pytest.param("wheel", marks=pytest.mark.slow), "editable"])
@pytest.mark.parametrize("mode", [[], ["-m"]])
def test_an_unrelated_hydra_app_runs_beside_pba_bench(tmp_path, request, install, mode):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    python = sys.executable
    if install == "wheel":
        venv = request.getfixturevalue("wheel_venv")
        python = str(venv / "bin/python")
        probe = "import hydra_plugins.pba_bench_sweeper.pba_sweeper as m; print(m.__file__)"
        where = subprocess.run([python, "-c", probe], cwd=tmp_path, env=env, capture_output=True, text=True,
                               check=True)
        assert where.stdout.startswith(str(venv))  # Hydra's scan finds the wheel's plugin
    (tmp_path / "app.py").write_text(MINIMAL_APP)
    proc = subprocess.run([python, "app.py", *mode, "+x=1"], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "unrelated app ran with {'x': 1}" in proc.stdout
    assert "Traceback" not in proc.stderr and "warnings from" not in proc.stderr
