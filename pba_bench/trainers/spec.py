"""``AlgoSpec``: a learner's contract, and the helpers its entries use (the registry collects them).

A learner family declares its entries beside its code (``trainers/<family>/__init__.py``: schema,
validation, ``AlgoSpec``s); ``pba_bench.trainers.registry`` gathers them into ``ALGOS``. This module
imports nothing of a learner, so a family's light ``__init__`` can build its entries from it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pba_bench.config import Plain

# What a rerun of a training run promises (docs/reproducing.md#what-a-rerun-promises).
EVERY_CPU = "every x86-64 CPU with AVX2 and FMA"  # compiled/fused code in a fixed order, no BLAS, no fastmath
ITS_CPU = "the CPU that made it"  # torch float32 (SB3): kernels chosen per CPU


def no_checks(cfg: Plain) -> None:
    """A learner without rules of its own beyond its schema's types."""


@dataclass(frozen=True)
class AlgoSpec:
    """A learner's contract. Required: ``name``, ``schema``, ``trainer``, its spaces and schemes.

    - ``schema``: the dataclass of its ``algo`` keys (defaults = the YAML's); ``schema_name`` its
      ConfigStore entry under ``algo/`` (learners of one family may share one);
    - ``trainer``: ``"module:function"``, ``function(run, on_progress) -> RunResult`` (a
      ``pba_bench.trainers.run.Run``); ``batch_trainer``: ``function(runs, on_progress) -> [RunResult]``
      for learners that train packed runs in lockstep (None: one after another);
    - ``observations`` / ``actions``: the gymnasium space kinds it trains on;
    - ``schemes``: the shaping schemes it implements (any other is one line before any work);
    - ``numerics_version``: bumped when the same config and seed would give other numbers;
    - ``reproducible_on``: ``EVERY_CPU`` or ``ITS_CPU``, what ``pba-bench-rerun`` promises;
    - ``validate(cfg)``: ``ConfigError`` for its own keys and combinations (after the schema, the
      env and the spaces are checked);
    - ``batchable_keys``: result keys (dotted) in which members of one lockstep batch may differ;
    - ``tunable_keys``: the keys the suite's tuning may vary (``pba_bench.report.suite``);
    - ``tasks``: the tasks it serves besides ``exact`` (an env analysis that trains nothing);
    - ``lookback_starts``: the ``scheme.lookback_start`` values it implements;
    - ``terminal_potential_tasks``: the tasks in which ``scheme.terminal_potential`` may be non-zero;
    - ``greedy``: ``"module:function"``, ``function(run, result) -> (act, for_env)``: the
      deterministic policy of a run's final parameters (``act``: obs batch -> actions; ``for_env``:
      one action -> what ``env.step`` takes), as its evaluation episodes play it, from a result
      whose ``params`` (or ``saved`` files) are the run's saved policy (``trainers.saved``); None
      where a learner saves none (a user's learner);
    - ``sampler``: ``"module:function"``, ``function(run, result, rng) -> (act, for_env)``: the
      stochastic policy the learner trained with, drawing from ``rng`` (``pba-bench-eval --sample``);
    - ``values``: ``"module:function"``, ``function(run, result) -> array``: a tabular learner's
      value of each observation (its policy map's colours); None: not tabular;
    - ``prefix_reruns``: a run's first K episodes do not depend on its episode budget, so
      ``pba-bench-rerun --episodes K`` can check them (False: a schedule spans the budget, as DQN's
      epsilon does);
    - ``step_budget``: it can train for ``max_env_steps`` env steps instead of ``episodes`` episodes;
    - ``variant``: what tells learners of one family apart inside its code (TD control: the TD
      target's bootstrap, ``max`` | ``sample`` | ``expected``); "" for a family of one.
    """

    name: str
    schema: type
    trainer: str
    observations: tuple[str, ...]
    actions: tuple[str, ...]
    schemes: tuple[str, ...]
    numerics_version: int = 1
    reproducible_on: str = EVERY_CPU
    schema_name: str = ""
    validate: Callable[[Any], None] = no_checks
    batch_trainer: str | None = None
    batchable_keys: tuple[str, ...] = ("seed",)
    tunable_keys: tuple[str, ...] = ()
    tasks: tuple[str, ...] = ("train",)
    lookback_starts: tuple[str, ...] = ("zero",)
    terminal_potential_tasks: tuple[str, ...] = ()
    greedy: str | None = None
    sampler: str | None = None
    values: str | None = None
    prefix_reruns: bool = True
    step_budget: bool = False
    variant: str = ""

    @property
    def lockstep(self) -> bool:
        """Packed runs of this learner train together in one call (``batch_trainer``)."""
        return self.batch_trainer is not None

    def train(self, run, on_progress: Callable[[int], None] | None = None):
        """Train one ``Run``; its ``RunResult``."""
        return load(self.trainer)(run, on_progress)

    def train_batch(self, runs: list, on_progress: Callable[[int], None] | None = None,
                    on_done: Callable[[int, object], None] | None = None) -> list:
        """Train packed ``Run``s in lockstep (``batch_trainer``); one ``RunResult`` each, and
        ``on_done(i, result)`` as each run finishes."""
        return load(self.batch_trainer)(runs, on_progress, on_done)

    def greedy_policy(self, run, result) -> tuple[Callable, Callable] | None:
        """(act, for_env): the deterministic policy of a finished run's parameters (``greedy``), or None."""
        return load(self.greedy)(run, result) if self.greedy else None

    def sampled_policy(self, run, result, rng) -> tuple[Callable, Callable] | None:
        """(act, for_env): the stochastic policy of a finished run's parameters (``sampler``), or None."""
        return load(self.sampler)(run, result, rng) if self.sampler else None

    def state_values(self, run, result):
        """A tabular learner's value per observation (``values``), or None."""
        return load(self.values)(run, result) if self.values else None


def load(path: str) -> Callable:
    """The function ``module:function`` names (imported on first use)."""
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


ANY = ("Box", "Discrete")
FINITE = ("Discrete",)
EVERY_SPACE = ("any",)  # a learner that reads the spaces itself (algo=external)


def fits(space, kinds: tuple[str, ...]) -> bool:
    """Whether a gymnasium space is of one of ``kinds`` (``EVERY_SPACE``: any space)."""
    return kinds == EVERY_SPACE or type(space).__name__ in kinds
