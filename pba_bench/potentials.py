"""Potentials from config: resolve ``scheme.potential=pkg.module:function``, check it, evaluate it.

A potential is a plain function: ``(obs, info) -> float`` for PBRS (a state potential),
``(obs, action, info) -> float`` for look-ahead / look-back PBA (an action potential), with any
keyword arguments from ``scheme.potential_kwargs``. It is looked up with
``hydra.utils.get_method`` (never ``eval``); an import failure or a signature that cannot take
those arguments is a one-line ``ConfigError`` naming the key, before any work starts. A value
that is not a finite scalar raises ``PotentialError`` at the first evaluation that returns it,
naming the potential, the state and the value.
"""

from __future__ import annotations

import inspect
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from hydra.utils import get_method
from omegaconf import DictConfig, OmegaConf

from pba_bench import schemes
from pba_bench.errors import ConfigError, PotentialError

# The schemes by what they need (their SchemeSpec.potential, pba_bench.schemes).
NO_POTENTIAL = schemes.needing("none")
STATE_SCHEMES = schemes.needing("state")
ACTION_SCHEMES = schemes.needing("action")
ADVICE_SCHEMES = schemes.needing("advice")  # a potential learned from scheme.advice_reward (trainers/td_control/)
# How each kind is called; an advice reward (DPBA, PIES) is called like an action potential, with
# the next observation where an action potential takes its info.
SIGNATURES = {"state": "(obs, info)", "action": "(obs, action, info)", "advice": "(obs, action, next_obs)"}
KIND_NAMES = {"state": "a PBRS potential", "action": "a PBA potential", "advice": "an advice reward"}


def vectorized(fn: Callable) -> Callable:
    """Mark a potential as also accepting a leading batch axis (k observations -> k values).

    The contract: the batched call equals k single calls, element by element. Batched trainers
    then call it once per step instead of once per agent.
    """
    fn.vectorized = True
    return fn


def default_path(env_name: str, scheme_name: str) -> str | None:
    """The paper's potential for an env and scheme, as the ``module:function`` the configs name."""
    if scheme_name in STATE_SCHEMES:
        return f"pba_bench.paper_potentials:{env_name}_pbrs"
    if scheme_name in ACTION_SCHEMES:
        return f"pba_bench.paper_potentials:{env_name}_pba"
    return None


@dataclass(frozen=True)
class Potential:
    """A resolved potential: ``kind`` is "state" (obs, info) or "action" (obs, action, info)."""

    path: str
    kind: str
    fn: Callable  # compared by identity: one function per path, and a cache key that cannot mix two
    kwargs: tuple[tuple[str, Any], ...] = ()
    key: str = "scheme.potential"  # what errors name: the config key, or "" for a wrapper's function

    @property
    def label(self) -> str:
        return f"{self.key}={self.path}" if self.key else self.path

    @property
    def is_vectorized(self) -> bool:
        return bool(getattr(self.fn, "vectorized", False))

    def _raw(self, obs, action, info):
        kw = dict(self.kwargs)
        try:
            return self.fn(obs, info, **kw) if self.kind == "state" else self.fn(obs, action, info, **kw)
        except Exception as exc:  # the user's function failed: say where, keep the cause chained
            where = f"obs={obs!r}" + ("" if action is None else f", action={action!r}")
            raise PotentialError(f"potential {self.label} raised {type(exc).__name__}: {exc} when called as "
                                 f"{SIGNATURES[self.kind]} with {where}") from exc

    def __call__(self, obs, info, action=None) -> float:
        """phi(obs, info) or phi(obs, action, info) as a float; ``PotentialError`` unless finite scalar."""
        value = self._raw(obs, action, info)
        if np.ndim(value) != 0:
            raise PotentialError(f"potential {self.label} returned a non-scalar {value!r} "
                                 f"(shape {np.shape(value)}) at obs={obs!r}: it must return one float")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise PotentialError(f"potential {self.label} returned {value!r} at obs={obs!r}: it must return "
                                 "one float") from None
        if not math.isfinite(number):
            raise PotentialError(f"potential {self.label} returned {number} at obs={obs!r}, action={action!r}: "
                                 "it must be finite")
        return number

    def many(self, obs: np.ndarray, actions: np.ndarray | None, info: dict) -> np.ndarray:
        """k values for k rows of ``obs`` (and ``actions``), sharing one ``info``; float64.

        Uses the batched call when the function is ``@vectorized``, k single calls otherwise.
        """
        if not self.is_vectorized:
            rows = range(len(obs))
            return np.array([self(obs[i], info, None if actions is None else actions[i]) for i in rows],
                            dtype=np.float64)
        values = np.asarray(self._raw(obs, actions, info), dtype=np.float64)
        if values.shape != (len(obs),):
            raise PotentialError(f"potential {self.label} (vectorized) returned shape {values.shape} for "
                                 f"{len(obs)} observations: it must return one value per observation")
        if not np.isfinite(values).all():
            i = int(np.flatnonzero(~np.isfinite(values))[0])
            raise PotentialError(f"potential {self.label} returned {values[i]} at obs={obs[i]!r}: it must be finite")
        return values


def import_function(path: str, key: str = "scheme.potential") -> Callable:
    """The function ``pkg.module:function`` (or ``pkg.module.function``) names; ``ConfigError``
    naming ``key`` if it cannot be imported."""
    hydra_log = logging.getLogger("hydra.utils")
    hydra_log.disabled = True  # get_method logs each failure; the ConfigError below is the one line
    try:
        return get_method(str(path).replace(":", "."))
    except Exception as exc:  # ImportError, AttributeError, ValueError: all mean "cannot find it"
        raise ConfigError(f"{key}={path} cannot be imported ({type(exc).__name__}: "
                          f"{str(exc).splitlines()[0]}); expected pkg.module:function") from None
    finally:
        hydra_log.disabled = False


def resolve(path: str, kind: str, kwargs: dict | None = None, key: str = "scheme.potential") -> Potential:
    """Import ``pkg.module:function`` (or ``pkg.module.function``) and check it takes the arguments
    of a ``kind`` potential ("state", "action" or "advice") plus ``kwargs``; ``ConfigError`` naming ``key``."""
    kwargs = dict(kwargs or {})
    fn = import_function(path, key)
    expected = SIGNATURES[kind]
    positional = (None, None) if kind == "state" else (None, None, None)
    try:
        inspect.signature(fn).bind(*positional, **kwargs)
    except TypeError as exc:
        extra = f" with keyword arguments {sorted(kwargs)}" if kwargs else ""
        raise ConfigError(f"{key}={path} has signature {inspect.signature(fn)}, which cannot be called as "
                          f"{expected}{extra} ({exc}); {KIND_NAMES[kind]} takes {expected}") from None
    except ValueError:  # builtins without a signature: trust them
        pass
    return Potential(path=path, kind=kind, fn=fn, kwargs=tuple(sorted(kwargs.items())), key=key)


def kind_of(scheme: str) -> str:
    """The kind of potential a shaping scheme takes: "state" (pbrs) or "action" (ahead, back)."""
    return "state" if scheme in STATE_SCHEMES else "action"


def _needs(scheme: str) -> str:
    return f"scheme={scheme} needs {'a state' if kind_of(scheme) == 'state' else 'an action'} potential"


def for_scheme(scheme: str, env_name: str, path: str | None = None, kwargs: dict | None = None) -> Potential | None:
    """The potential a scheme uses (``path`` or the paper's), or None for ``none``; ``ConfigError``
    for a scheme name no code implements (never a silent run without a potential)."""
    if scheme in NO_POTENTIAL or scheme in ADVICE_SCHEMES:
        return None
    if scheme not in STATE_SCHEMES + ACTION_SCHEMES:
        raise ConfigError(f"scheme={scheme} is not a known scheme; allowed: {', '.join(schemes.NAMES)}")
    return resolve(path or default_path(env_name, scheme), kind_of(scheme), kwargs)


@dataclass(frozen=True)
class AdviceReward:
    """A resolved advice reward R'(obs, action, next_obs) -> float (``scheme.advice_reward``), the
    arbitrary reward DPBA and PIES turn into a learned potential: a ``Potential`` of kind "advice"
    (its checks: a finite scalar, or ``PotentialError`` naming it and where)."""

    potential: Potential

    @property
    def path(self) -> str:
        return self.potential.path

    def __call__(self, obs, action, next_obs) -> float:
        """R'(obs, action, next_obs) as a float."""
        return self.potential(obs, next_obs, action)


def resolve_advice(path: str) -> AdviceReward:
    """Import ``scheme.advice_reward`` and check it can be called as (obs, action, next_obs)."""
    return AdviceReward(resolve(path, "advice", key="scheme.advice_reward"))


@dataclass(frozen=True)
class Scheme:
    """What a trainer needs of a shaping scheme: its name and its resolved potential (None: none).

    ``lookback_start``: phi(s_-1, a_-1) at an episode's first step, "zero" or "start_up" (the
    gridworld's phi(start, up), the authors' code); ``terminal_potential``: phi of terminal states
    for PBRS (0 by convention). Both are read by the tabular actor-critic only.
    ``state_path`` / ``action_path`` (with ``kwargs``): the state and action potentials a Q-table may
    start from (``algo.q_init``). ``advice`` ... ``xi_episodes``: DPBA's and PIES's keys
    (``advice``: the resolved ``scheme.advice_reward``).
    """

    name: str
    potential: Potential | None = None
    lookback_start: str = "zero"
    terminal_potential: float = 0.0
    state_path: str | None = None
    action_path: str | None = None
    kwargs: tuple[tuple[str, Any], ...] = ()
    advice: AdviceReward | None = None
    advice_lr: float = 0.1
    acts_on: str = "q"
    xi_episodes: int = 100

    @property
    def learned(self) -> bool:
        """Whether the scheme learns its potential from an advice reward (DPBA, PIES)."""
        return self.name in ADVICE_SCHEMES

    def init_potential(self, kind: str) -> Potential:
        """The state ("state") or action ("action") potential a Q-table starts from
        (``scheme.state_potential`` / ``scheme.action_potential``); ``ConfigError`` if it has none."""
        path = self.state_path if kind == "state" else self.action_path
        key = f"scheme.{kind}_potential"
        if not path:
            init = "potential" if kind == "state" else "action_potential"
            raise ConfigError(f"{key}=None is not allowed: algo.q_init={init} needs {'a state' if kind == 'state' else 'an action'} "
                              f"potential {SIGNATURES[kind]} -> float; set {key}=pkg.module:function")
        return resolve(path, kind, dict(self.kwargs), key=key)


def from_config(scheme_cfg, env_name: str) -> Scheme:
    """The ``Scheme`` of a composed ``scheme`` config group (name, potential, potential_kwargs).

    ``ConfigError`` naming ``scheme.potential`` if a shaping scheme has none, or it cannot be
    imported or called as its kind requires.
    """
    name, path = scheme_cfg.name, scheme_cfg.get("potential")
    if name in ADVICE_SCHEMES and not scheme_cfg.get("advice_reward"):
        raise ConfigError(f"scheme.advice_reward=None is not allowed: scheme={name} needs an advice reward "
                          f"{SIGNATURES['advice']} -> float; set scheme.advice_reward=pkg.module:function")
    if name not in (*NO_POTENTIAL, *ADVICE_SCHEMES) and not path:
        kind = kind_of(name)
        raise ConfigError(f"scheme.{kind}_potential={path} is not allowed: {_needs(name)} {SIGNATURES[kind]} -> float "
                          f"and env={env_name} has none built in; set "
                          f"scheme.{kind}_potential=pkg.module:function (or scheme.potential= for this scheme alone)")
    kwargs = scheme_cfg.get("potential_kwargs")
    kwargs = OmegaConf.to_container(kwargs, resolve=True) if isinstance(kwargs, DictConfig) else dict(kwargs or {})
    advice = resolve_advice(scheme_cfg.advice_reward) if name in ADVICE_SCHEMES else None
    return Scheme(name, for_scheme(name, env_name, path, kwargs), str(scheme_cfg.get("lookback_start", "zero")),
                  float(scheme_cfg.get("terminal_potential", 0.0)), scheme_cfg.get("state_potential"),
                  scheme_cfg.get("action_potential"), tuple(sorted(kwargs.items())), advice,
                  float(scheme_cfg.get("advice_lr", 0.1)), str(scheme_cfg.get("acts_on", "q")),
                  int(scheme_cfg.get("xi_episodes", 100)))


def as_scheme(scheme: Scheme | str, env) -> Scheme:
    """A ``Scheme``; a bare name gets the env config's built-in potential of its kind
    (``env.state_potential`` / ``env.action_potential``; handy in tests). ``ConfigError`` if it has none."""
    if isinstance(scheme, Scheme):
        return scheme
    paths = dict(state_path=getattr(env, "state_potential", None), action_path=getattr(env, "action_potential", None))
    if scheme not in STATE_SCHEMES + ACTION_SCHEMES:
        return Scheme(scheme, **paths)
    kind = kind_of(scheme)
    path = getattr(env, f"{kind}_potential", None)
    if not path:
        raise ConfigError(f"{_needs(scheme)} and env={env.name} has none built in: pass a potentials.Scheme")
    return Scheme(scheme, resolve(path, kind, key=f"env.{kind}_potential"), **paths)
