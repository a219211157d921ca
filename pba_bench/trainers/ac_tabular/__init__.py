"""Tabular AC-PBA (``algo=ac_tabular``): its schema, validation and ``AlgoSpec``, light to import.

The learner itself (numba) is ``loop.py``: the compiled segment, its plain reference, the
tables the driver (``pba_bench.trainers.driver``) reads. Its names are reachable from here too
(``ac_tabular.train``), imported on first use.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from pba_bench import schemes
from pba_bench.config import Plain, require
from pba_bench.trainers.spec import FINITE, AlgoSpec

ACTOR_UPDATES = ("softmax", "taken_action")  # algo.actor_update


@dataclass
class AcTabularConfig:
    """``algo=ac_tabular``'s keys (defaults: conf/algo/ac_tabular.yaml's)."""

    name: str = "ac_tabular"
    lr_actor: float = 0.2
    lr_critic: float = 0.001
    gamma: float = 1.0
    actor_update: str = "softmax"  # softmax (the policy gradient of every action) | taken_action


def validate(cfg: Plain) -> None:
    """``ConfigError`` for an ``algo.actor_update`` it does not implement."""
    require(cfg.algo.actor_update in ACTOR_UPDATES, "algo.actor_update", cfg.algo.actor_update,
            f"one of {list(ACTOR_UPDATES)}")


_LOOP = "pba_bench.trainers.ac_tabular.loop"
SPECS = (
    AlgoSpec("ac_tabular", AcTabularConfig, f"{_LOOP}:train_run", FINITE, FINITE, schemes.FIXED,
             validate=validate, tunable_keys=("algo.lr_actor", "algo.lr_critic"),
             lookback_starts=("zero", "start_up"), terminal_potential_tasks=("train",),
             greedy=f"{_LOOP}:greedy", sampler=f"{_LOOP}:sampler", values=f"{_LOOP}:values"),
)


def __getattr__(name: str):
    """The learner's own names (``train``, ``train_reference``, ...), from ``loop`` on first use."""
    if name.startswith("__") or name == "loop":
        raise AttributeError(name)
    return getattr(importlib.import_module(f"{__name__}.loop"), name)
