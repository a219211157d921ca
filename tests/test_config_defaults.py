"""One source of each default: the YAML under ``conf/`` and the dataclass schemas agree.

A schema (``config.Config``, ``config.SchemeConfig``, each ``AlgoSpec.schema`` and ``EnvSpec.schema``)
holds every key's default; a YAML file may repeat a key, for its comment, only with the schema's value (its
``name`` aside, and a value that reads another key: ``${...}``). ``conf/config.yaml``'s
``hydra.job.config.override_dirname.exclude_keys`` is ``sweep.NON_RESULT_KEYS``: a key that
never changes what a run computes never names its folder either.
"""

import dataclasses
from pathlib import Path

import pytest
from omegaconf import MISSING

from pba_bench import build, config, files, sweep
from pba_bench.envs import registry as envs
from pba_bench.trainers import registry as algos

CONF = Path(__file__).resolve().parents[1] / "conf"


def _keys(path: Path) -> dict:
    """A config file's own keys (its defaults list left out)."""
    data = files.yaml_data(path.read_text()) or {}
    return {k: v for k, v in data.items() if k not in ("defaults", "hydra")}


def _disagreements(path: Path, schema: type, own: tuple[str, ...] = ("name",)) -> list[str]:
    """``key: yaml -> schema`` for each key of ``path`` the schema lacks or defaults otherwise."""
    defaults = build._defaults(schema)
    fields = {f.name for f in dataclasses.fields(schema)}
    out = []
    for key, value in _keys(path).items():
        if key not in fields:
            out.append(f"{key}: not a key of {schema.__name__}")
        elif key in own or (isinstance(value, str) and "${" in value):
            continue
        elif value == "???":
            if key in defaults and defaults[key] != MISSING:
                out.append(f"{key}: required in the YAML, {defaults[key]!r} in {schema.__name__}")
        elif key not in defaults or defaults[key] != value or isinstance(value, bool) != isinstance(defaults[key], bool):
            out.append(f"{key}: {value!r} in the YAML, {defaults.get(key, '<no default>')!r} in {schema.__name__}")
    return out


@pytest.mark.parametrize("name", list(algos.ALGOS))
def test_each_algo_yaml_repeats_only_its_schema_defaults(name):
    path = CONF / "algo" / f"{name}.yaml"
    assert path.is_file(), f"algo={name} has no {path.relative_to(CONF.parent)}"
    assert _keys(path)["name"] == name
    assert _disagreements(path, algos.spec(name).schema) == []


def test_every_algo_yaml_is_a_registered_algo():
    assert sorted(p.stem for p in (CONF / "algo").glob("*.yaml")) == sorted(algos.ALGOS)


@pytest.mark.parametrize("name", list(envs.ENVS))
def test_each_env_yaml_repeats_only_its_schema_defaults(name):
    # conf/env/<name>.yaml of a registered env (the gym presets, cartpole.yaml ..., set env=gym's keys on purpose)
    path = CONF / "env" / f"{name}.yaml"
    assert _keys(path)["name"] == name
    assert _disagreements(path, envs.spec(name).schema) == []


@pytest.mark.parametrize("path", sorted((CONF / "scheme").glob("*.yaml")), ids=lambda p: p.stem)
def test_each_scheme_yaml_repeats_only_the_scheme_schema_defaults(path):
    assert _keys(path)["name"] == path.stem
    assert _disagreements(path, config.SchemeConfig) == []


def test_config_yaml_repeats_only_the_top_level_schema_defaults():
    assert _disagreements(CONF / "config.yaml", config.Config, own=()) == []


def test_exclude_keys_are_the_non_result_keys():
    hydra = files.yaml_data((CONF / "config.yaml").read_text())["hydra"]
    assert hydra["job"]["config"]["override_dirname"]["exclude_keys"] == list(sweep.NON_RESULT_KEYS)


def test_the_disagreement_check_sees_a_changed_default(tmp_path):
    path = tmp_path / "sarsa.yaml"
    path.write_text("name: sarsa\nlr: 0.2\nepsilon: 0.1\nbogus: 1\n")
    assert _disagreements(path, algos.spec("sarsa").schema) == [
        "lr: 0.2 in the YAML, 0.1 in TdControlConfig", "bogus: not a key of TdControlConfig"]
