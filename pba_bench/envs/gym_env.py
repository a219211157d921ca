"""``env=gym env.id=<id>``: any registered Gymnasium env, including a user's ``module:Name-v0``.

``env.kwargs`` go to ``gymnasium.make``; ``env.max_episode_steps`` and ``env.reward_threshold``
default to the id's registration (``gymnasium.spec(id)``). Keyword arguments never change the
registered threshold (``FrozenLake-v1`` with ``map_name: 8x8`` keeps 4x4's 0.70): set
``env.reward_threshold`` then. The env has no built-in potentials; shaping schemes need
``scheme.state_potential`` / ``scheme.action_potential`` (or ``scheme.potential``).

Convergence (``convergence``): the run converged at the first episode n at which the mean return
over the last ``converge_window`` episodes (100: Gym's "solved" window) reaches the threshold,
provided the mean over all episodes from that window to the end of training stays at least the
threshold. An env without a threshold reports ``converged: null``. Toy-text envs (FrozenLake,
CliffWalking, Taxi) and envs with an ``outcome_model()`` get a compiled tabular model
(``pba_bench.envs.tabular``). ``env.advice_reward`` is the default ``scheme.advice_reward`` of
``scheme=dpba`` / ``pies`` (null: none built in).
"""

from __future__ import annotations

import functools
import importlib
import json
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from pba_bench.config import Plain, finite, require
from pba_bench.envs import tabular
from pba_bench.envs.spec import EnvSpec
from pba_bench.errors import ConfigError


@dataclass
class GymConfig:
    """``env=gym``: a Gymnasium id (conf/env/gym.yaml)."""

    name: str = "gym"
    id: str | None = None  # e.g. CartPole-v1, or my_module:MyEnv-v0 (imported, then looked up)
    kwargs: dict[str, Any] = field(default_factory=dict)  # keyword arguments of gymnasium.make
    max_episode_steps: int | None = None  # null: the id's registered time limit
    reward_threshold: float | None = None  # null: the id's registered threshold (none: converged is null)
    default_episodes: int = 200
    converge_window: int = 100  # Gym's "solved" window: mean return over 100 consecutive episodes
    state_potential: str | None = None  # no built-in potentials: set scheme.state_potential / action_potential
    action_potential: str | None = None
    advice_reward: str | None = None  # R'(obs, action, next_obs) for scheme=dpba | pies (null: set scheme.advice_reward)


def registered(env_id: str):
    """The ``gymnasium`` spec of an id, importing its module first for the ``module:Name-v0`` form.

    ``ConfigError`` naming ``env.id`` if the module or the id is unknown."""
    module, _, name = env_id.rpartition(":")
    if module:
        try:
            importlib.import_module(module)
        except Exception as exc:  # ImportError or the module's own error: one line either way
            raise ConfigError(f"env.id={env_id} is not allowed: module {module} cannot be imported "
                              f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})") from None
    try:
        return gym.spec(name)
    except gym.error.Error as exc:
        raise ConfigError(f"env.id={env_id} is not allowed: {str(exc).splitlines()[0]} (a registered Gymnasium "
                          "id, or module:Name-v0 for an env your module registers)") from None


def _kwargs(env_cfg) -> dict:
    kwargs = env_cfg.kwargs
    return dict(kwargs) if isinstance(kwargs, dict) else dict(kwargs.items())


def max_episode_steps(env_cfg) -> int | None:
    """The time limit: ``env.max_episode_steps``, else the id's registered one (None if neither)."""
    if env_cfg.max_episode_steps is not None:
        return int(env_cfg.max_episode_steps)
    return registered(env_cfg.id).max_episode_steps


def reward_threshold(env_cfg) -> float | None:
    """``env.reward_threshold``, else the id's registered one (None if neither)."""
    if env_cfg.reward_threshold is not None:
        return float(env_cfg.reward_threshold)
    value = registered(env_cfg.id).reward_threshold
    return None if value is None else float(value)


def make(env_cfg, render_mode: str | None = None) -> gym.Env:
    """``gymnasium.make(id, max_episode_steps=..., **kwargs)`` (and ``render_mode`` when given)."""
    spec = registered(env_cfg.id)
    extra = {"render_mode": render_mode} if render_mode is not None else {}
    return gym.make(spec.id, max_episode_steps=max_episode_steps(env_cfg), **_kwargs(env_cfg), **extra)


def _key(env_cfg) -> str:
    return json.dumps([env_cfg.id, _kwargs(env_cfg), env_cfg.max_episode_steps], sort_keys=True, default=str)


@functools.lru_cache(maxsize=64)
def _made(key: str):
    """(observation space, action space, toy-text model or None) of one ``_key``: the env made once."""
    env_id, kwargs, steps = json.loads(key)
    env = gym.make(registered(env_id).id, max_episode_steps=steps, **kwargs)
    try:
        return env.observation_space, env.action_space, tabular.model_of(env)
    finally:
        env.close()


def tabular_model(env_cfg) -> tabular.OutcomeModel | None:
    """The compiled tabular model of a toy-text id (FrozenLake, CliffWalking, Taxi) or of an env with
    its own ``outcome_model()``, else None."""
    return _made(_key(env_cfg))[2]


def convergence(env_cfg, curve: dict) -> dict:
    """See the module docstring; ``converged`` is None (with ``converge_note``) without a threshold."""
    threshold = reward_threshold(env_cfg)
    if threshold is None:
        return {"converged": None, "episodes_to_converge": None, "converge_threshold": None,
                "converge_note": f"{env_cfg.id} has no reward threshold: set env.reward_threshold"}
    n = episodes_to_sustained_mean(curve["env_return"], env_cfg.converge_window, threshold)
    return {"converged": n is not None, "episodes_to_converge": n, "converge_threshold": threshold}


def episodes_to_sustained_mean(returns: np.ndarray, window: int, threshold: float) -> int | None:
    """The first n >= window whose trailing-``window`` mean return is >= ``threshold`` and for which
    the mean over episodes n-window+1 .. the last is >= ``threshold`` too; None if there is none."""
    returns = np.asarray(returns, np.float64)
    total = len(returns)
    if total < window:
        return None
    cumulative = np.r_[0.0, np.cumsum(returns)]
    ends = np.arange(window, total + 1)  # n, 1-based
    trailing = (cumulative[ends] - cumulative[ends - window]) / window
    tail = (cumulative[total] - cumulative[ends - window]) / (total - ends + window)
    hits = np.flatnonzero((trailing >= threshold) & (tail >= threshold))
    return int(ends[hits[0]]) if hits.size else None


def validate(cfg: Plain) -> None:
    """``ConfigError`` for ``env=gym``'s keys (the id must exist and make with its kwargs)."""
    e = cfg.env
    require(e.id is not None, "env.id", e.id, "a Gymnasium id for env=gym, e.g. env.id=CartPole-v1 or "
            "env.id=my_module:MyEnv-v0")
    spec = registered(e.id)
    require(e.max_episode_steps is None or e.max_episode_steps >= 1, "env.max_episode_steps", e.max_episode_steps,
            "an integer >= 1, or null for the id's own time limit")
    require(max_episode_steps(e) is not None, "env.max_episode_steps", e.max_episode_steps,
            f"an integer >= 1: {e.id} has no time limit of its own")
    require(e.reward_threshold is None or finite(e.reward_threshold), "env.reward_threshold", e.reward_threshold,
            "a finite number, or null for the id's own")
    require(e.converge_window >= 1, "env.converge_window", e.converge_window, "an integer >= 1")
    try:
        _made(_key(e))
    except ConfigError:
        raise
    except Exception as exc:  # the env's constructor rejected the kwargs (or failed)
        raise ConfigError(f"env.kwargs={_kwargs(e)} is not allowed: gymnasium.make({spec.id!r}) says "
                          f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}") from None


SPEC = EnvSpec(name="gym", schema=GymConfig, make=make, convergence=convergence, validate=validate,
               tabular_model=tabular_model, termination_is_success=False)
