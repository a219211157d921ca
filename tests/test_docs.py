"""The docs stay true: links and images resolve, every README shell line runs (or is marked
long-running), and the configuration reference lists every key the schemas define."""

import dataclasses
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from pba_bench import config
from pba_bench.envs import registry
from pba_bench.trainers import registry as algo_registry

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
LONG = "long-running"
# Mountain-car, SB3 and env=gym lines run on a tiny budget; gridworld lines run as written (seconds).
TINY = ["episodes=2", "env.max_episode_steps=30"]


def bash_blocks(text: str) -> list[list[str]]:
    return [block.strip().splitlines() for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S)]


def test_docs_pages_exist_and_say_what_they_cover():
    for page in PAGES[1:]:
        lines = page.read_text().splitlines()
        assert lines[0].startswith("# ") and lines[2].startswith("What this page covers"), page.name


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_every_relative_link_and_image_resolves(page):
    missing = []
    for target in LINK.findall(page.read_text()):
        if re.match(r"^[a-z]+://", target) or target.startswith("#"):
            continue
        if not (page.parent / target.split("#")[0]).exists():
            missing.append(target)
    assert not missing, f"{page.name}: {missing}"


def test_the_readme_is_short_and_its_set_up_is_what_ci_runs():
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 190  # reference material (the suite's full table too) lives in docs/
    setup = bash_blocks(readme)[0]
    assert setup == ['pip install -e ".[dev]"', "pytest"]
    ci = (ROOT / ".ci/run").read_text().splitlines()
    assert all(line in ci for line in setup)


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_every_readme_shell_line_runs_or_is_marked_long_running(tmp_path):
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    ran = 0
    for block in bash_blocks((ROOT / "README.md").read_text())[1:]:
        for line in block:
            command, _, comment = line.partition("#")
            command = command.strip()
            if not command or LONG in comment:
                continue
            if re.search(r"\benv=(?!puddle_jump\b)", command) or "algo=sb3" in command:
                command += " " + " ".join(TINY)
            proc = subprocess.run(command, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True,
                                  timeout=600)
            assert proc.returncode == 0, f"{line}\n{proc.stderr}"
            assert "Traceback" not in proc.stderr, line
            ran += 1
    assert ran >= 3
    assert (tmp_path / "outputs/sweeps/quick/convergence_table.md").is_file()


def test_the_docs_own_environment_is_the_shipped_example():
    from pba_bench.examples import corridor

    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "docs/potentials.md").read_text(), flags=re.S)
    assert Path(corridor.__file__).read_text() in blocks


def _sections(text: str) -> dict[str, str]:
    parts = re.split(r"^## (.+)$", text, flags=re.M)
    return {parts[i]: parts[i + 1] for i in range(1, len(parts), 2)}


def _documented_keys(section: str) -> set[str]:
    return set(re.findall(r"^\| `([A-Za-z_]+)` \|", section, flags=re.M))


def _schemas():
    yield "Top-level keys", config.Config
    yield "`scheme`", config.SchemeConfig
    for name, spec in registry.ENVS.items():
        yield f"`env={name}`", spec.schema
    for name, algo in algo_registry.ALGOS.items():
        yield f"`algo={name}`", algo.schema


@pytest.mark.parametrize("heading, schema", list(_schemas()), ids=[h for h, _ in _schemas()])
def test_the_configuration_reference_lists_every_key_of_every_schema(heading, schema):
    sections = _sections((ROOT / "docs/configuration.md").read_text())
    matching = [text for title, text in sections.items() if heading in title]
    assert matching, f"docs/configuration.md has no section for {heading}"
    missing = {f.name for f in dataclasses.fields(schema)} - _documented_keys(matching[0])
    assert not missing, f"{heading}: {sorted(missing)} not in docs/configuration.md"
