"""Tabular soft Q-learning with PBRS (``algo=soft_q``, paper Sec. IV): its schema, validation and
``AlgoSpec``, light to import.

The learner itself (numba) is ``loop.py``: the compiled segment, its plain reference, Prop. 2's
experiment (``equivalence``). Its names are reachable from here too (``soft_q.train``), imported
on first use.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from pba_bench.config import Plain, finite, require
from pba_bench.trainers.spec import FINITE, AlgoSpec, load

Q_INITS = ("zero", "potential")  # algo.q_init: Q0 = 0, or Q0 + phi(s) (Prop. 2)


@dataclass
class SoftQConfig:
    """``algo=soft_q``'s keys (defaults: conf/algo/soft_q.yaml's)."""

    name: str = "soft_q"
    alpha: float = 1.0  # temperature
    gamma: float = 0.99  # < 1: with gamma = 1 the entropy bonus makes soft values unbounded
    lr: float = 0.1  # lambda in eq. 11
    q_init: str = "zero"  # zero | potential (Q0 + phi(s), Prop. 2)


def validate(cfg: Plain) -> None:
    """``ConfigError`` for soft-Q's own keys, and for a Q0 + phi without one phi per observation."""
    require(cfg.algo.gamma < 1.0, "algo.gamma", cfg.algo.gamma,
            "< 1 for soft_q (with gamma = 1 the entropy bonus can make soft values grow without bound: on "
            "the gridworld alpha*ln 5 per step outweighs the -0.05 step cost)")
    require(finite(cfg.algo.alpha) and cfg.algo.alpha > 0, "algo.alpha", cfg.algo.alpha, "a finite temperature > 0")
    require(cfg.algo.lr <= 1.0, "algo.lr", cfg.algo.lr, "a learning rate in (0, 1]")
    require(cfg.algo.q_init in Q_INITS, "algo.q_init", cfg.algo.q_init, "zero or potential")
    load("pba_bench.trainers.soft_q.loop:check_q_init")(cfg)


_LOOP = "pba_bench.trainers.soft_q.loop"
SPECS = (
    AlgoSpec("soft_q", SoftQConfig, f"{_LOOP}:train_run", FINITE, FINITE, ("none", "pbrs"),
             validate=validate, tunable_keys=("algo.lr", "algo.alpha"),
             tasks=("train", "soft_q_equivalence"), terminal_potential_tasks=("soft_q_equivalence",),
             greedy=f"{_LOOP}:greedy", sampler=f"{_LOOP}:sampler", values=f"{_LOOP}:values"),
)


def __getattr__(name: str):
    """The learner's own names (``train``, ``train_reference``, ``equivalence``, ...), from ``loop`` on first use."""
    if name.startswith("__") or name == "loop":
        raise AttributeError(name)
    return getattr(importlib.import_module(f"{__name__}.loop"), name)
