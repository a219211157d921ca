"""Your own learner under the whole benchmark: ``algo=external algo.train=my_pkg.my_module:train``.

The contract. pba-bench calls ``train(env, *, seed, episodes, gamma, **hyperparams)`` once per run:

- ``env`` is a gymnasium env made by the env layer for the run (its time limit included),
  wrapped with the scheme's shaping at ``algo.gamma``: ``none`` as it is, ``pbrs`` by
  ``PotentialShaping``, ``back`` by ``LookBackAdvice`` (the env's own reward in
  ``info["env_reward"]``). pba-bench neither resets nor seeds it: the learner calls
  ``env.reset(seed=seed)``.
- ``scheme=ahead`` cannot be a reward wrapper (its F needs the learner's next action): a learner
  that declares a ``potential`` keyword gets the scheme's action potential, ``potential(obs,
  info, action) -> float``, and the unshaped env, and does the shaping itself; one that does not is
  refused in one line before any work. A learner may declare ``potential`` for the other schemes
  too: it then receives their potential as well (and the env stays wrapped).
- ``hyperparams`` are ``algo.hyperparams.*``.
- It returns one mapping per episode, in order, with at least ``env_return``, ``length`` and
  ``terminated`` (the curve's ``reached_goal``); any other numeric key becomes a curve column
  (the same keys in every episode). pba-bench adds ``shaped_return`` and the env's own columns
  from what its outermost wrapper saw, and checks the result after the call: one mapping per
  episode, every key present and finite, and lengths that match the steps the env took; a
  violation is a ``LearnerError`` (one line, exit 2).

The run record holds the SHA-256 of the learner's module file (``pba_bench.fingerprint``), so a changed
learner is a one-line mismatch when a sweep resumes, never a silent reuse of old runs.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Mapping

import numpy as np

from pba_bench import potentials, schemes
from pba_bench.config import Plain, require
from pba_bench.errors import ConfigError, LearnerError
from pba_bench.trainers.episodes import make_recorded_env
from pba_bench.trainers.result import CURVE_COLUMNS, RunResult, curve_arrays
from pba_bench.trainers.run import Run

REQUIRED = ("env_return", "length", "terminated")
RESERVED = ("env", "seed", "episodes", "gamma", "potential")  # set by pba-bench, not by algo.hyperparams


def resolve(path: str) -> Callable:
    """The training function ``algo.train`` names; ``ConfigError`` naming the key if it cannot be
    imported or is not a function."""
    fn = potentials.import_function(path, key="algo.train")
    require(callable(fn), "algo.train", path, "a function train(env, *, seed, episodes, gamma, **hyperparams)")
    return fn


def takes_potential(fn: Callable) -> bool:
    """Whether the learner declares a ``potential`` keyword (and so does look-ahead's shaping itself)."""
    return "potential" in inspect.signature(fn).parameters


def validate(cfg: Plain) -> None:
    """``algo=external``'s own rules: the function, its signature, ``scheme=ahead``, no evaluation plan."""
    require(cfg.algo.train not in (None, "", "???"), "algo.train", cfg.algo.train,
            "pkg.module:function, your training function (e.g. algo.train=pba_bench.examples.reinforce:train)")
    fn = resolve(cfg.algo.train)
    hyper = dict(cfg.algo.hyperparams)
    clash = sorted(set(RESERVED) & hyper.keys())
    require(not clash, f"algo.hyperparams.{clash[0] if clash else ''}", hyper.get(clash[0]) if clash else None,
            "env, seed, episodes, gamma and potential are set by pba-bench (algo.gamma for gamma)")
    try:
        inspect.signature(fn).bind(None, seed=0, episodes=1, gamma=0.99, **hyper)
    except TypeError as exc:
        raise ConfigError(f"algo.train={cfg.algo.train} cannot be called as train(env, *, seed, episodes, gamma"
                          f"{''.join(', ' + k for k in hyper)}) ({exc})") from None
    require(not schemes.by_learner(cfg.scheme.name) or takes_potential(fn), "scheme", cfg.scheme.name,
            f"{', '.join(schemes.WRAPPABLE[:-1])} or {schemes.WRAPPABLE[-1]} for algo.train={cfg.algo.train}: look-ahead advice is no reward wrapper, so "
            "algo=external runs it only for a learner that declares a `potential` keyword and shapes itself")
    require(cfg.eval_every == 0, "eval_every", cfg.eval_every,
            "0 for algo=external (pba-bench cannot play your policy; return evaluation numbers as extra keys)")
    require(cfg.save_every == 0, "save_every", cfg.save_every,
            "0 for algo=external (pba-bench does not save your learner's policy)")


def _check(episodes_out, episodes: int, path: str) -> list[Mapping]:
    """The learner's per-episode mappings, checked: ``LearnerError`` naming the first violation."""
    if isinstance(episodes_out, Mapping) or not hasattr(episodes_out, "__len__"):
        raise LearnerError(f"algo.train={path} returned {type(episodes_out).__name__}: it must return a list of "
                           f"one mapping per episode")
    rows = list(episodes_out)
    if len(rows) != episodes:
        raise LearnerError(f"algo.train={path} returned {len(rows)} episodes, the run asked for {episodes}")
    keys = list(rows[0].keys()) if rows and isinstance(rows[0], Mapping) else []
    for k, row in enumerate(rows, start=1):
        if not isinstance(row, Mapping):
            raise LearnerError(f"algo.train={path}: episode {k} is a {type(row).__name__}, not a mapping")
        missing = [key for key in (*REQUIRED, *keys) if key not in row]
        if missing:
            raise LearnerError(f"algo.train={path}: episode {k} lacks {', '.join(missing)} "
                               f"(every episode needs {', '.join(REQUIRED)} and the keys of episode 1)")
        for key in keys:
            value = row[key]
            if isinstance(value, (bool, np.bool_)) and key != "terminated":
                value = float(value)
            if not isinstance(value, (int, float, np.integer, np.floating, np.bool_)) or not math.isfinite(float(value)):
                raise LearnerError(f"algo.train={path}: episode {k} has {key}={value!r}: every value must be a "
                                   "finite number")
    return rows


def _check_against_env(rows: list[Mapping], seen: dict, episodes: int, path: str) -> None:
    """``LearnerError`` unless each episode's ``env_return`` and ``terminated`` are what the env's own
    recorder saw (the env's reward summed, not the shaped one; within 1e-9 for float sums in
    another order)."""
    for k, (row, env_return, ended) in enumerate(zip(rows, seen["env_return"][:episodes],
                                                     seen["reached_goal"][:episodes]), start=1):
        if not math.isclose(float(row["env_return"]), float(env_return), rel_tol=1e-9, abs_tol=1e-9):
            what = " (the shaped return)" if math.isclose(float(row["env_return"]), float(seen["shaped_return"][k - 1]),
                                                          rel_tol=1e-9, abs_tol=1e-9) else ""
            raise LearnerError(f"algo.train={path}: episode {k} has env_return={float(row['env_return'])!r}{what}, "
                               f"but the env's own rewards sum to {float(env_return)!r}: env_return is the "
                               "unshaped return (info['env_reward'] under a shaping wrapper)")
        if bool(row["terminated"]) != bool(ended):
            raise LearnerError(f"algo.train={path}: episode {k} has terminated={bool(row['terminated'])}, but the "
                               f"env's episode {'terminated' if ended else 'was truncated or cut'}")


def train_run(run: Run, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """Train a ``Run`` with the user's function (see the module docstring); its checked curve."""
    fn = resolve(run.algo.train)
    ahead = schemes.by_learner(run.scheme.name)  # the learner shapes itself: the env stays unshaped
    recorded = make_recorded_env(run.env, run.env_spec, potentials.Scheme(schemes.BASELINE) if ahead else run.scheme,
                                 run.algo.gamma)
    extra = {"potential": run.scheme.potential} if takes_potential(fn) else {}
    try:
        episodes_out = fn(recorded, seed=run.seed, episodes=run.episodes, gamma=run.algo.gamma,
                          **dict(run.algo.hyperparams), **extra)
    finally:
        recorded.close()
    rows = _check(episodes_out, run.episodes, run.algo.train)
    seen = recorded.curve
    if len(seen["length"]) < run.episodes or [int(r["length"]) for r in rows] != seen["length"][:run.episodes]:
        raise LearnerError(f"algo.train={run.algo.train}: its episode lengths {[int(r['length']) for r in rows][:5]}"
                           f"... are not the {len(seen['length'])} episodes the env ran "
                           f"({seen['length'][:5]}...): return one mapping per finished episode, in order")
    _check_against_env(rows, seen, run.episodes, run.algo.train)
    own = [k for k in rows[0] if k not in REQUIRED]
    curve = {"env_return": [float(r["env_return"]) for r in rows],
             "shaped_return": seen["shaped_return"][:run.episodes],
             "length": [int(r["length"]) for r in rows],
             "reached_goal": [bool(r["terminated"]) for r in rows],
             **{c: seen[c][:run.episodes] for c in seen if c not in CURVE_COLUMNS},
             **{k: [float(r[k]) for r in rows] for k in own}}
    if on_progress is not None:
        on_progress(run.episodes)
    arrays = curve_arrays(curve)
    return RunResult(curve=arrays, env_steps=int(arrays["length"].sum()), extra_columns=tuple(own))
