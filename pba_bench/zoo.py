"""The RL Zoo's tuned hyperparameters (``algo.preset=zoo``, ``budget=zoo``), read as package data.

The entries are rl-baselines3-zoo's own files, ``rl_zoo3/hyperparams/{a2c,ppo,dqn}.yml`` of the
installed ``rl_zoo3`` (extra ``zoo``), found with ``importlib.util.find_spec`` and never imported:
importing ``rl_zoo3`` patches gymnasium's ``TimeLimit`` for the whole process
(``rl_zoo3/gym_patches.py``), which would change every other run's time limits.

``resolve`` (called by ``pba_bench.build.with_presets``) writes an entry into a composed config before it is validated or recorded, so a run's
``config.yaml`` holds the values it trained with and a resumed sweep compares like with like:
``algo.n_envs``, ``algo.normalize``, ``algo.gamma``, ``algo.policy`` take the entry's values unless
given on the command line, ``algo.hyperparams`` are the entry's arguments under the ones given,
and ``budget=zoo`` sets ``max_env_steps`` to the entry's ``n_timesteps``. Strings stay as the Zoo
writes them (``lin_0.001``, ``dict(net_arch=[256, 256])``); ``constructor_kwargs`` turns them into
what SB3's constructors take, as the Zoo's ``ExperimentManager`` does.
"""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.util
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pba_bench import files, literal
from pba_bench.config import Plain, require
from pba_bench.errors import ConfigError

ZOO_FILES = {"sb3_a2c": "a2c", "sb3_ppo": "ppo", "sb3_dqn": "dqn"}  # algo name -> the Zoo's hyperparams file
PRESETS = ("sb3", "zoo")  # algo.preset: SB3's own defaults | the Zoo's entry for the env
# Entry keys pba-bench does not run (wrappers and stacking would change the env the shaping sees).
REFUSED = ("env_wrapper", "vec_env_wrapper", "frame_stack", "callback", "env_kwargs", "monitor_kwargs",
           "replay_buffer_class", "replay_buffer_kwargs")
SCHEDULES = ("learning_rate", "clip_range", "clip_range_vf")  # the keys the Zoo turns from lin_<x> into schedules
PRESET_KEYS = ("n_envs", "normalize", "gamma", "policy")  # algo keys an entry sets unless given


@dataclass(frozen=True)
class Preset:
    """One Zoo entry, split into what pba-bench keys hold and the learner's constructor arguments."""

    env_id: str
    n_timesteps: int
    n_envs: int = 1
    normalize: bool | dict = False
    gamma: float | None = None  # None: the entry leaves SB3's default
    policy: str = "MlpPolicy"
    hyperparams: dict[str, Any] = field(default_factory=dict)


def installed() -> bool:
    """Whether ``rl_zoo3`` is installed (without importing it)."""
    return importlib.util.find_spec("rl_zoo3") is not None


def version() -> str | None:
    """The installed rl_zoo3's version (recorded in a study's MANIFEST), or None."""
    try:
        return importlib.metadata.version("rl_zoo3")
    except importlib.metadata.PackageNotFoundError:
        return None


def hyperparams_file(algo_name: str) -> Path:
    """The Zoo's YAML for an SB3 learner; ``ConfigError`` if rl_zoo3 is not installed."""
    spec = importlib.util.find_spec("rl_zoo3")
    require(spec is not None and spec.origin is not None, "algo.preset", "zoo",
            "it needs the RL Zoo's hyperparameters: pip install -e \".[zoo]\"")
    return Path(spec.origin).parent / "hyperparams" / f"{ZOO_FILES[algo_name]}.yml"


@functools.lru_cache(maxsize=None)
def entries(algo_name: str) -> dict[str, dict]:
    """Every entry of the Zoo's file for ``algo_name`` (``sb3_a2c | sb3_ppo | sb3_dqn``)."""
    return files.yaml_data(hyperparams_file(algo_name).read_text())


def _normalize(value: Any, env_id: str) -> bool | dict:
    if isinstance(value, str):  # the Zoo's "{'norm_obs': False, 'norm_reward': True}"
        value = literal.parse(value, f"normalize of the Zoo's {env_id}")
    return value if isinstance(value, dict) else bool(value)


def preset(algo_name: str, env_id: str) -> Preset:
    """The Zoo's entry for a gymnasium id; ``ConfigError`` naming the ids that have one otherwise,
    or the entry's key that pba-bench does not run."""
    table = entries(algo_name)
    if env_id not in table:
        have = sorted(k for k, v in table.items() if "-v" in k and _runnable(v))
        raise ConfigError(f"algo.preset=zoo is not allowed: the RL Zoo has no {ZOO_FILES[algo_name]} entry for "
                          f"{env_id}; it has one for {', '.join(have)}")
    entry = dict(table[env_id])
    refused = [k for k in REFUSED if k in entry]
    require(not refused, "algo.preset", "zoo", f"an env whose Zoo entry needs no {', '.join(refused)} "
            f"({ZOO_FILES[algo_name]}'s {env_id} does; pba-bench shapes the env itself)")
    gamma = entry.pop("gamma", None)
    return Preset(env_id=env_id, n_timesteps=int(float(entry.pop("n_timesteps"))), n_envs=int(entry.pop("n_envs", 1)),
                  normalize=_normalize(entry.pop("normalize", False), env_id),
                  gamma=None if gamma is None else float(gamma), policy=str(entry.pop("policy", "MlpPolicy")),
                  hyperparams=entry)


def _runnable(entry: Any) -> bool:
    """An entry pba-bench can run: a mapping that needs none of the ``REFUSED`` keys."""
    return isinstance(entry, dict) and not any(k in entry for k in REFUSED)


def _given_keys(overrides: Iterable[str]) -> set[str]:
    """The dotted keys a list of Hydra overrides sets (``algo.gamma=0.9`` -> ``algo.gamma``)."""
    keys = set()
    for line in overrides:
        key = line.split("=", 1)[0].lstrip("+~")
        keys.add(key)
    return keys


def applies(cfg: Plain) -> bool:
    """Whether a composed config asks for the Zoo (``algo.preset=zoo`` or ``budget=zoo``)."""
    return (cfg.get("algo") or {}).get("preset", "sb3") == "zoo" or cfg.get("budget", "episodes") == "zoo"


def resolve(cfg: Plain, overrides: Iterable[str], env_id: str):
    """``cfg`` (a ``config.Plain`` for which ``applies``) with the Zoo's entry for the gymnasium id
    ``env_id`` written in, and ``budget=zoo``'s step budget; the keys named by ``overrides`` (the
    run's command line) are left as given."""
    algo = cfg.algo
    require(algo.name in ZOO_FILES, "algo.preset" if algo.get("preset") == "zoo" else "budget", "zoo",
            f"for algo={' or algo='.join(ZOO_FILES)} only")
    require(algo.get("preset") == "zoo", "budget", "zoo", "with algo.preset=zoo (the Zoo entry's n_timesteps)")
    entry = preset(algo.name, env_id)
    given = _given_keys(overrides)
    new_algo = dict(algo)
    for key in PRESET_KEYS:
        value = getattr(entry, key)
        if f"algo.{key}" not in given and value is not None:
            new_algo[key] = value
    new_algo["hyperparams"] = {**entry.hyperparams, **dict(algo.get("hyperparams") or {})}
    out = type(cfg)({**cfg, "algo": type(algo)(new_algo)})
    if cfg.get("budget") == "zoo" and "max_env_steps" not in given:
        out["max_env_steps"] = entry.n_timesteps
    return out


def linear_schedule(initial: float):
    """The Zoo's ``lin_<x>``: x times the remaining progress (1 at the start, 0 at the end)."""
    return lambda progress_remaining: progress_remaining * initial


def constructor_kwargs(hyperparams: dict) -> dict:
    """SB3 constructor arguments from ``algo.hyperparams`` as the Zoo writes them: ``lin_<x>``
    schedules, ``policy_kwargs`` strings parsed into data (``pba_bench.literal``: never evaluated), ``train_freq`` lists
    as tuples."""
    out = dict(hyperparams)
    for key in SCHEDULES:
        value = out.get(key)
        if isinstance(value, str):
            require(value.startswith("lin_"), f"algo.hyperparams.{key}", value, "a number or lin_<number>")
            try:
                out[key] = linear_schedule(float(value[4:]))
            except ValueError:
                raise ConfigError(f"algo.hyperparams.{key}={value} is not allowed: a number or lin_<number>") from None
    if isinstance(out.get("policy_kwargs"), str):
        out["policy_kwargs"] = literal.parse(out["policy_kwargs"], "algo.hyperparams.policy_kwargs")
    if isinstance(out.get("train_freq"), list):
        out["train_freq"] = tuple(out["train_freq"])
    return out
