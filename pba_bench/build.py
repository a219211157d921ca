"""From a validated config to the objects a trainer takes, and from a recorded ``config.yaml``
back to today's form.

A run record (``config.yaml``) is a ``record`` block, then the resolved task config. The block
holds the numerics version of the code that computed the run (its ``AlgoSpec``'s), the package
version, the SHA-256 of the config's YAML, so that a truncated or edited file is told from a
complete one, the CPU it ran on and the SHA-256 of each user module the run calls (``pba_bench.fingerprint``). Reading a record (``read_recorded``, ``read_recorded_data``) migrates legacy forms (records
from before versioning have no block) and gives every key added since at its schema default,
which by the rule in ``pba_bench.config`` reproduces the behaviour from before the key.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import inspect
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from pba_bench import __version__, config, files, fingerprint, machine, potentials, tasks
from pba_bench.config import require
from pba_bench.envs import registry
from pba_bench.errors import ConfigError, DamagedRunError
from pba_bench.trainers import registry as algos
from pba_bench.trainers.evaluation import Plan
from pba_bench.trainers.run import Run

# An experiment's summary (exact analyses solve linear systems with the BLAS of the machine)
# promises its floats within these; a training run what its AlgoSpec's ``reproducible_on`` says.
EXACT_RTOL, EXACT_ATOL = 1e-9, 1e-12
RECORD_KEY = "record"
RECORD_FIELDS = {"numerics_version", "package_version", "config_sha256"}
UNVERSIONED = {"numerics_version": 1, "package_version": None}


def numerics_version(cfg: DictConfig | dict) -> int:
    """The numerics version this code computes a config's results with (its algo's spec). An algo's
    version is bumped when the same config and seed would give other numbers, never for new keys
    whose defaults keep the old numbers; records made before versioning read as version 1."""
    return algos.spec(cfg["algo"]["name"]).numerics_version


def _digest(body: str) -> str:
    return hashlib.sha256(body.encode()).hexdigest()


def recorded_data(cfg) -> dict:
    """The resolved config as a run records it: plain data, the potential keys its run never reads
    as null (``fingerprint.unused_keys``: they are no part of what it computed)."""
    data = config.data(cfg)
    for key in fingerprint.unused_keys(data):
        group, leaf = key.split(".")
        if leaf in data.get(group, {}):
            data[group][leaf] = None
    return data


def record_text(cfg: DictConfig) -> str:
    """The ``config.yaml`` text of a run: its ``record`` block, then the resolved config
    (``recorded_data``). The block holds the SHA-256 of every user module the run calls
    (``fingerprint.modules``)."""
    body = files.yaml_text(recorded_data(cfg))
    record = {"numerics_version": numerics_version(cfg), "package_version": __version__,
              "config_sha256": _digest(body), "cpu": machine.cpu_model(), "modules": fingerprint.modules(cfg)}
    return files.yaml_text({RECORD_KEY: record}) + body


def config_digest(path: Path) -> str | None:
    """The ``config_sha256`` of a run record's block (None for a record made before it had one)."""
    data = files.read_record_file(path, files.yaml_data)
    record = data.get(RECORD_KEY) if isinstance(data, dict) else None
    return record.get("config_sha256") if isinstance(record, dict) else None


def read_recorded_data(path: Path) -> tuple[dict, dict]:
    """(config in today's form as resolved plain dicts, record) from a run's ``config.yaml``; see ``upgraded``.

    ``DamagedRunError`` naming the file if it is missing, unreadable, not a run config, or does
    not match its record's checksum (truncated or edited).
    """
    data = files.read_record_file(path, files.yaml_data)
    if not isinstance(data, dict):
        raise DamagedRunError(f"{files.CONFIG} unreadable (not a mapping)")
    record = data.pop(RECORD_KEY, None)
    if record is None:
        record = dict(UNVERSIONED)
    else:
        record = record if isinstance(record, dict) else {}
        if not RECORD_FIELDS <= record.keys():
            raise DamagedRunError(f"{files.CONFIG} has an incomplete record block (lacks "
                                  f"{', '.join(sorted(RECORD_FIELDS - record.keys()))})")
        if record["config_sha256"] != _digest(files.yaml_text(data)):
            raise DamagedRunError(f"{files.CONFIG} does not match its record's checksum (truncated or edited)")
    _check_shape(data)
    data = upgraded(data)
    if any("${" in str(v) for group in data.values() if isinstance(group, dict) for v in group.values()):
        try:  # schema defaults that read other keys (never the record's own values: see _check_shape)
            data = OmegaConf.to_container(OmegaConf.create(data), resolve=True)
        except OmegaConfBaseException as exc:
            raise DamagedRunError(f"{files.CONFIG} unreadable (a default reads a key it lacks: "
                                  f"{type(exc).__name__})") from None
    return data, record


def _check_shape(data: dict) -> None:
    """``DamagedRunError`` unless recorded data is a run config this code wrote: env, algo and
    scheme groups with a name each, and no interpolation (``${...}``, e.g. ``${oc.env:SECRET}``): a
    record is stored resolved, and is read as data, never resolved again."""
    for group in ("env", "algo", "scheme"):
        if not isinstance(data.get(group), dict) or not isinstance(data[group].get("name"), str):
            raise DamagedRunError(f"{files.CONFIG} unreadable (not a run config: no {group}.name)")
    hidden = next((s for s in config.strings(data) if "${" in s), None)
    if hidden is not None:
        raise DamagedRunError(f"{files.CONFIG} holds an interpolation ({hidden!r}): a run's record is resolved data, "
                              "so this file was not written by pba-bench; refused (it is never resolved)")


def read_recorded(path: Path) -> tuple[DictConfig, dict]:
    """``read_recorded_data`` with the config as a ``DictConfig``."""
    data, record = read_recorded_data(path)
    return OmegaConf.create(data), record


LEGACY_POTENTIAL_KEYS = ("u0", "u1", "advice_high")


def _upgrade_potentials(data: dict) -> dict:
    # Runs recorded before potentials were configurable (up to commit f1ca013) kept the gridworld's
    # potential parameters in env.u0/u1/advice_high and had no scheme.potential: they become the
    # paper's function and, where they differ from its defaults, scheme.potential_kwargs.
    scheme, env = data["scheme"], data["env"]
    if "potential" in scheme:
        return data
    legacy = {k: env.pop(k) for k in LEGACY_POTENTIAL_KEYS if k in env}
    potential = potentials.for_scheme(scheme["name"], env["name"])
    scheme["potential"] = potential.path if potential else None
    defaults = {k: p.default for k, p in inspect.signature(potential.fn).parameters.items()} if potential else {}
    scheme["potential_kwargs"] = {k: v for k, v in legacy.items() if k in defaults and v != defaults[k]}
    return data


def _defaults(schema) -> dict:
    """The schema's fields that have defaults, as plain values (MISSING fields left out)."""
    out = {}
    for f in dataclasses.fields(schema):
        if f.default is not dataclasses.MISSING:
            out[f.name] = f.default
        elif f.default_factory is not dataclasses.MISSING:
            out[f.name] = f.default_factory()
    return out


def upgraded(data: dict) -> dict:
    """A recorded config (plain dicts) in today's form: legacy potentials migrated, later keys at
    their defaults. Recorded values always win; a key the record lacks gets its schema default, so
    an old run reads exactly like one recorded today (a resumed sweep sees no mismatch, a rerun
    computes the same numbers). ``data`` is left unchanged."""
    data = _upgrade_potentials(copy.deepcopy(data))
    env_spec = registry.ENVS.get(data["env"]["name"])
    algo_spec = algos.ALGOS.get(data["algo"]["name"])
    groups = {"env": env_spec.schema if env_spec else None,
              "algo": algo_spec.schema if algo_spec else None, "scheme": config.SchemeConfig}
    top = {k: v for k, v in _defaults(config.Config).items() if k not in groups}
    data = {**top, **data}
    for group, schema in groups.items():
        if schema is not None:  # an unknown name is left for validate() to reject
            data[group] = {**_defaults(schema), **data[group]}
    return data


def upgrade_recorded(cfg: DictConfig) -> DictConfig:
    """``upgraded`` for a ``DictConfig``."""
    return OmegaConf.create(upgraded(OmegaConf.to_container(cfg)))


def register_configs() -> None:
    """Store every schema in Hydra's ConfigStore: the core ones and each registered env's."""
    config.register_configs()
    registry.register_schemas()
    algos.register_schemas()


def to_objects(cfg: config.Plain) -> tuple[Any, potentials.Scheme, Any]:
    """The (env, ``potentials.Scheme``, algo) instances of a validated config."""
    env = registry.spec(cfg.env.name).schema(**config.data(cfg.env))
    algo = algos.spec(cfg.algo.name).schema(**config.data(cfg.algo))
    for key, value in vars(algo).items():  # lists (layer sizes) hashable and immutable inside a frozen Run
        if isinstance(value, list):
            setattr(algo, key, tuple(value))
    return env, potentials.from_config(cfg.scheme, cfg.env.name), algo


def _space_line(space) -> str:
    return f"{type(space).__name__}{tuple(space.shape) if type(space).__name__ == 'Box' else ''}"


def check_spaces(algo_name: str, env) -> None:
    """``ConfigError`` in one line unless ``algo_name`` can train on the env's spaces (its spec's
    ``observations`` and ``actions``)."""
    obs_space, act_space = registry.spaces(env)
    algo = algos.spec(algo_name)
    obs_kinds, act_kinds = algo.observations, algo.actions
    if not (algos.fits(obs_space, obs_kinds) and algos.fits(act_space, act_kinds)):
        raise ConfigError(
            f"algo={algo_name} is not allowed: {registry.describe(env)} has observations {_space_line(obs_space)} and "
            f"actions {_space_line(act_space)}; algo={algo_name} trains on {' or '.join(obs_kinds)} observations "
            f"and {' or '.join(act_kinds)} actions")


def check(cfg: config.Plain) -> tuple[Any, potentials.Scheme, Any]:
    """Everything a run could fail on before its first update, raised before any work, in a fixed
    order: the config's own keys (``config.validate``; Hydra checked the schema's types), the env's
    keys (its spec's ``validate``), the algo against the env's spaces and its own rules
    (``trainers.registry.validate``), then the rules that join them, the potential evaluated where
    the env's trainers first call it. Returns the (env, scheme, algo) objects it checked."""
    cfg = config.plain(cfg)
    config.validate(cfg)
    env_spec = registry.spec(cfg.env.name)
    env_spec.validate(cfg)
    env = env_spec.schema(**cfg.env)
    check_spaces(cfg.algo.name, env)
    algos.validate(cfg)
    for need in tasks.spec(cfg.task).needs:  # what the experiment needs of the env
        if need == "exact_analysis":
            require(env_spec.exact_analysis is not None, "env", env.name,
                    f"one of {[n for n, s in registry.ENVS.items() if s.exact_analysis]} for experiment={cfg.task}")
        else:
            if not (env_spec.tabular_model and env_spec.tabular_model(env)):
                raise ConfigError(f"{registry.describe(env)} is not allowed: {tasks.NEED_TEXT[need]} for "
                                  f"experiment={cfg.task}")
    env, scheme, algo = to_objects(cfg)
    require(cfg.scheme.lookback_start == "zero" or env_spec.first_advice_action is not None, "scheme.lookback_start",
            cfg.scheme.lookback_start, f"zero for {registry.describe(env)} (start_up is the gridworld's phi(start, up))")
    if scheme.potential is not None:
        probe(env_spec, scheme.potential, env)
    return env, scheme, algo


def with_presets(cfg, overrides) -> config.Plain:
    """A composed config with its presets written in (``algo.preset=zoo``, ``budget=zoo``:
    ``pba_bench.zoo.resolve``), the keys its command line ``overrides`` set kept as given: the
    config a run is validated with and records. Applied once, where a run's config is composed."""
    from pba_bench import zoo

    cfg = config.plain(cfg)
    if not zoo.applies(cfg):
        return cfg
    env_spec = registry.spec(cfg.env.name)
    return zoo.resolve(cfg, overrides, registry.gym_id(env_spec.schema(**cfg.env)))


def make_run(cfg: config.Plain) -> Run:
    """The ``Run`` of a config, after ``check``: what trainers take (built once per run)."""
    cfg = config.plain(cfg)
    env, scheme, algo = check(cfg)
    return Run(env=env, env_spec=registry.spec(env.name), scheme=scheme, algo=algo, algo_spec=algos.spec(algo.name),
               seed=int(cfg.seed), episodes=int(cfg.episodes),
               evaluation=Plan(int(cfg.eval_every), int(cfg.eval_episodes), int(cfg.save_every) if cfg.save_policy else 0,
                               bool(cfg.diagnostics), every_steps=int(cfg.get("eval_every_steps", 0))),
               task=cfg.task, max_env_steps=None if cfg.get("max_env_steps") is None else int(cfg.max_env_steps),
               save_policy=bool(cfg.get("save_policy", True)), logger=str(cfg.get("logger", "none")))


def probe(env_spec, potential: potentials.Potential, env) -> None:
    """Evaluate a potential as the env's trainers first will: its ``probe``, else at a reset
    observation (with the first action of the space for an action potential)."""
    if env_spec.probe is not None:
        env_spec.probe(potential, env)
        return
    gym_env = env_spec.make(env)
    try:
        obs, info = gym_env.reset(seed=0)
        space = gym_env.action_space
        action = 0 if type(space).__name__ == "Discrete" else np.clip(np.zeros(space.shape), space.low, space.high
                                                                       ).astype(space.dtype)
        potential(obs, info, None if potential.kind == "state" else action)
    finally:
        gym_env.close()
