"""The experiment tasks as specs: every ``task`` (``experiment=<name>``, or ``train``) and how it runs on a ``Run``.

A ``TaskSpec`` says what a task needs of the env (``needs``: a compiled tabular model, an exact
analysis), which function runs it on a built ``Run`` (``run``, ``module:function`` returning the
summary's own keys; None for ``train``, which the learner's ``AlgoSpec`` trains) and how its
summary reads in one line (``one_line``). ``config`` validates ``task`` against ``NAMES``,
``build.check`` the env against ``needs``, ``runner`` runs and prints through the entry; which
learners serve a task is their ``AlgoSpec.tasks``. A new experiment is one entry here, its module
and ``conf/experiment/<name>.yaml``; ``tests/test_tasks.py`` runs every entry.

Light: functions are named by import path and loaded on first use, so any layer may read it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

from pba_bench.errors import ConfigError

NEEDS = ("tabular_model", "exact_analysis")  # what a task may need of the env's spec
NEED_TEXT = {"tabular_model": "an env with a compiled tabular model (the gridworld, FrozenLake, CliffWalking, Taxi, "
                              "an env with an outcome_model)",
             "exact_analysis": "an env with an exact analysis"}


@dataclass(frozen=True)
class TaskSpec:
    """One task. ``run``: ``"module:function"``, ``function(run) -> dict`` (the summary's keys beyond
    ``task`` and ``timing``); ``one_line``: ``"module:function"``, ``function(summary) -> str``;
    ``needs``: what of ``NEEDS`` the env must offer; ``reads``: the scheme's potential kinds
    (``state``, ``action``) the task reads whatever the scheme (``scheme.<kind>_potential``: part of
    its record and identity, ``pba_bench.fingerprint``); ``summary``: one line for docs and help."""

    name: str
    summary: str
    run: str | None = None
    one_line: str | None = None
    needs: tuple[str, ...] = ()
    reads: tuple[str, ...] = ()

    def execute(self, run) -> dict:
        """The task's summary keys for a built ``Run``."""
        return _load(self.run)(run)

    def describe(self, summary: dict) -> str:
        """A short human reading of a summary this task wrote."""
        return _load(self.one_line)(summary)


def _load(path: str) -> Callable:
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


TRAIN = "train"
TASKS: dict[str, TaskSpec] = {t.name: t for t in (
    TaskSpec(TRAIN, "train a learner (its AlgoSpec's train), one curve per run"),
    TaskSpec("soft_q_equivalence", "Prop. 2: soft-Q with PBRS from Q0 = unshaped soft-Q from Q0 + phi, update by update",
             run="pba_bench.trainers.soft_q.loop:equivalence_of", one_line="pba_bench.tasks:equivalence_line",
             needs=("tabular_model",)),
    TaskSpec("wiewiora_equivalence",
             "Wiewiora 2003 (a) PBRS = Q0 + Phi(s), (b) look-ahead on Q + phi = Q0 + phi(s,a), for TD control",
             run="pba_bench.trainers.td_equivalence:summary", one_line="pba_bench.tasks:pairs_line",
             needs=("tabular_model",), reads=("state", "action")),  # PBRS from Phi(s), look-ahead from phi(s, a)
    TaskSpec("exact", "the env's exact analysis on its known model (no sampling)", run="pba_bench.tasks:exact_analysis",
             one_line="pba_bench.tasks:exact_line", needs=("exact_analysis",)),
)}
NAMES = tuple(TASKS)
EXPERIMENTS = tuple(n for n in NAMES if n != TRAIN)  # conf/experiment/<name>.yaml each


def spec(name: str) -> TaskSpec:
    """The spec of ``task=<name>``; ``ConfigError`` naming the allowed names otherwise."""
    try:
        return TASKS[name]
    except KeyError:
        raise ConfigError(f"task={name} is not allowed: one of {list(NAMES)}") from None


def exact_analysis(run) -> dict:
    """``experiment=exact``: the env spec's exact analysis of the run's env."""
    return run.env_spec.exact_analysis(run.env)


def _equivalence(p: dict) -> str:
    return (f"max |dQ - dQ'| = {p['max_abs_delta_q_gap']:.3g} over {p['steps_compared']} updates "
            f"({p['terminal_transitions']} terminal), max |Q' - Q - phi| = {p['max_abs_q_gap_final']:.3g}, "
            f"actions agree: {p['actions_agree']}")


def equivalence_line(summary: dict) -> str:
    """One pair's comparison (Prop. 2)."""
    return _equivalence(summary)


def pairs_line(summary: dict) -> str:
    """A line per compared pair (Wiewiora's (a) ``pbrs`` and (b) ``ahead``)."""
    return "\n".join(f"{name}: {_equivalence(p)}" for name, p in summary.items() if name in ("pbrs", "ahead"))


def exact_line(summary: dict) -> str:
    """The gridworld's exact analysis: J*, the best memoryless policy, its visits and episode length."""
    probs = ", ".join(f"{a} {p:.4f}" for a, p in summary["policy_at_aliased_observation"].items())
    return (f"p_jump={summary['p_jump']} alias={summary['alias']}\n"
            f"  J* (fully observed) = {summary['j_star_mdp']:.6f}\n"
            f"  best memoryless J   = {summary['j_best_memoryless']:.6f} "
            f"(certified optimal: {summary['certified_optimal']}, deterministic: {summary['deterministic']})\n"
            f"  its action probabilities at the aliased observation {next(iter(summary['expected_visits']))}: {probs}\n"
            f"  expected visits {summary['expected_visits']}\n"
            f"  expected episode length = {summary['expected_episode_length']:.6f}")
