"""Tabular TD control with advice (``algo=q_learning | sarsa | expected_sarsa``): the schema,
validation and ``AlgoSpec`` entries, light to import.

One family, one loop: the three learners differ only in the TD target's bootstrap, their spec's
``variant`` (``BOOTSTRAPS``): ``max`` (Q-learning: max_b Q(s', b)), ``sample`` (SARSA: Q(s', a'),
a' the next behaviour action) and ``expected`` (Expected SARSA, van Seijen et al. 2009:
sum_b pi(b|s') Q(s', b) under the behaviour policy). The learner itself (numba) is ``loop.py``;
its names are reachable from here too (``td_control.train_run``), imported on first use.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from pba_bench import schemes
from pba_bench.config import Plain, finite, require
from pba_bench.trainers.spec import FINITE, AlgoSpec, load

BOOTSTRAPS = ("max", "sample", "expected")  # AlgoSpec.variant: the TD target's bootstrap at s'
EXPLORATIONS = ("epsilon_greedy", "boltzmann")  # algo.exploration
Q_INITS = ("zero", "potential", "action_potential")  # algo.q_init


@dataclass
class TdControlConfig:
    """``algo=q_learning`` / ``sarsa`` / ``expected_sarsa``'s keys (defaults: conf/algo/<name>.yaml's)."""

    name: str = "q_learning"  # q_learning | sarsa | expected_sarsa
    lr: float = 0.1  # alpha
    gamma: float = 0.99
    exploration: str = "epsilon_greedy"  # epsilon_greedy | boltzmann
    epsilon: float = 0.1  # epsilon of the first episode
    epsilon_final: float = 0.0  # epsilon of episode k of E: epsilon + (epsilon_final - epsilon) * k / E
    temperature: float = 1.0  # boltzmann: pi(a|o) proportional to exp(value / temperature)
    q_init: str = "zero"  # zero | potential (Q0 = Phi(s)) | action_potential (Q0 = phi(s, a))


def validate(cfg: Plain) -> None:
    """``ConfigError`` for the family's own keys, and for a Q0 potential without one value per observation."""
    a = cfg.algo
    require(a.lr <= 1.0, "algo.lr", a.lr, "a learning rate in (0, 1]")
    require(a.exploration in EXPLORATIONS, "algo.exploration", a.exploration, f"one of {list(EXPLORATIONS)}")
    for key in ("epsilon", "epsilon_final"):
        require(finite(a[key]) and 0.0 <= a[key] <= 1.0, f"algo.{key}", a[key], "a probability in [0, 1]")
    require(finite(a.temperature) and a.temperature > 0, "algo.temperature", a.temperature, "a finite temperature > 0")
    require(a.q_init in Q_INITS, "algo.q_init", a.q_init, f"one of {list(Q_INITS)}")
    load("pba_bench.trainers.td_control.loop:check_q_init")(cfg)


_LOOP = "pba_bench.trainers.td_control.loop"
_FAMILY = dict(schema=TdControlConfig, schema_name="td_control_schema", trainer=f"{_LOOP}:train_run",
               observations=FINITE, actions=FINITE, schemes=schemes.NAMES, validate=validate,
               tunable_keys=("algo.lr",), tasks=("train", "wiewiora_equivalence"), greedy=f"{_LOOP}:greedy",
               sampler=f"{_LOOP}:sampler", values=f"{_LOOP}:values")
SPECS = (
    AlgoSpec("q_learning", variant="max", **_FAMILY),
    AlgoSpec("sarsa", variant="sample", **_FAMILY),
    AlgoSpec("expected_sarsa", variant="expected", **_FAMILY),
)


def __getattr__(name: str):
    """The learner's own names (``train_run``, ``choose``, ``reference_run``, ...), from ``loop`` on first use."""
    if name.startswith("__") or name == "loop":
        raise AttributeError(name)
    return getattr(importlib.import_module(f"{__name__}.loop"), name)
