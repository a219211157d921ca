"""The env registry: every ``env=<name>`` choice and its ``EnvSpec`` (see ``pba_bench.envs.spec``).

A new env is one module with a schema and a ``SPEC``, one entry in ``ENVS`` and one
``conf/env/<name>.yaml``; the tests parametrised over ``ENVS`` pick it up.
"""

from __future__ import annotations

import dataclasses
import functools
import json

import numpy as np

from pba_bench.envs import gym_env, mountain_car, puddle_jump, tabular
from pba_bench.envs.spec import EnvSpec
from pba_bench.errors import ConfigError

ENVS: dict[str, EnvSpec] = {spec.name: spec for spec in (puddle_jump.SPEC, mountain_car.SPEC, gym_env.SPEC)}


def spec(name: str) -> EnvSpec:
    """The spec of ``env=<name>``; ``ConfigError`` naming the allowed names otherwise."""
    try:
        return ENVS[name]
    except KeyError:
        raise ConfigError(f"env={name} is not a known env; allowed: {', '.join(ENVS)}") from None


def register_schemas() -> None:
    """Store every env's schema in Hydra's ConfigStore as ``env/<name>_schema``."""
    from hydra.core.config_store import ConfigStore

    for name, env_spec in ENVS.items():
        ConfigStore.instance().store(group="env", name=f"{name}_schema", node=env_spec.schema)


def _key(env_cfg) -> str:
    data = dataclasses.asdict(env_cfg) if dataclasses.is_dataclass(env_cfg) else dict(env_cfg)
    return json.dumps(data, sort_keys=True, default=str)


@functools.lru_cache(maxsize=128)
def _made(key: str):
    data = json.loads(key)
    env_spec = ENVS[data["name"]]
    env = env_spec.make(env_spec.schema(**data))
    try:
        return env.observation_space, env.action_space, env.spec.max_episode_steps, env.spec.id
    finally:
        env.close()


def spaces(env_cfg):
    """(observation space, action space) of an env config (``spec.make`` once per distinct config)."""
    return _made(_key(env_cfg))[:2]


def time_limit(env_cfg) -> int:
    """The env's time limit in steps, as its ``make`` applies it."""
    return int(_made(_key(env_cfg))[2])


def gym_id(env_cfg) -> str:
    """The gymnasium id of the env an env config makes (``env=mountain_car``: MountainCarContinuous-v0)."""
    return str(_made(_key(env_cfg))[3])


def potential_tables(env_cfg, potential, model) -> tuple:
    """(phi_s, phi_sa) of a potential over a tabular model's states: the spec's ``tabulate``, else
    ``tabular.potential_tables`` (called with info = {})."""
    env_spec = spec(env_cfg.name)
    if env_spec.tabulate is not None:
        return env_spec.tabulate(potential, env_cfg)
    return tabular.potential_tables(potential, model)


def observation_table(env_cfg, potential, model) -> tuple[np.ndarray, bool]:
    """A potential per observation, from ``potential_tables`` over a tabular model's states: (n_obs,)
    for a state potential, (n_obs, n_actions) for an action one; and whether the states that share
    an observation (the aliased gridworld's two) share its values, as a table over observations needs."""
    phi_s, phi_sa = potential_tables(env_cfg, potential, model)
    table = phi_s if potential.kind == "state" else phi_sa
    per_obs = np.zeros((model.n_obs, *table.shape[1:]))
    per_obs[model.obs_of] = table
    return per_obs, bool(np.array_equal(per_obs[model.obs_of], table))


def describe(env_cfg) -> str:
    """How errors name an env: ``env=gym env.id=CartPole-v1``, ``env=mountain_car``."""
    return f"env={env_cfg.name}" + (f" env.id={env_cfg.id}" if getattr(env_cfg, "id", None) else "")
