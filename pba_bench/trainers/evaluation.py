"""Evaluation episodes: every ``every`` training episodes, ``episodes`` episodes with the greedy
(Discrete: argmax) or mean (Box) action, on envs of their own.

Evaluation never touches what training draws or updates: its envs are separate ``make()`` envs,
reset with seeds of their own (``seeds``: the same m seeds at every evaluation point of a run, so
successive points differ only by the policy), and the policy is read, never sampled. A run's
training curve is therefore the same bytes with evaluation on or off (tested).

``eval.csv`` has one row per evaluation point: ``episode`` (training episodes done),
``env_steps`` (training env steps done), ``return_mean`` and ``return_std`` (population std) of the
env return over the m episodes, ``length_mean``, ``terminated_share``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pba_bench.envs import registry
from pba_bench.envs.vector import GymBatch

COLUMNS = ("episode", "env_steps", "return_mean", "return_std", "length_mean", "terminated_share")


@dataclass(frozen=True)
class Plan:
    """``every``: training episodes between evaluation points (0: no evaluation); ``episodes``: m per
    point; ``snapshot_every``: training episodes between saved policy snapshots (0: none; the
    final policy is saved anyway); ``diagnostics``: the loops record their per-episode
    diagnostics (``pba_bench.trainers.diagnostics``); ``every_steps``: training env steps between
    evaluation points too (learners with a step budget; 0: none)."""

    every: int = 0
    episodes: int = 10
    snapshot_every: int = 0
    diagnostics: bool = True
    every_steps: int = 0

    def steps_due(self, before: int, after: int) -> bool:
        """Whether a multiple of ``every_steps`` lies in (before, after]: an evaluation point falls
        after the training step that took the env steps from ``before`` to ``after``."""
        return self.every_steps > 0 and after // self.every_steps > before // self.every_steps

    def evaluates(self, done: int, total: int) -> bool:
        """Whether an evaluation point falls after ``done`` of ``total`` training episodes: every
        ``every``-th, and the last one (so a run always ends with a final evaluation)."""
        return self.every > 0 and done > 0 and (done % self.every == 0 or done == total)

    def snapshots(self, done: int, total: int) -> bool:
        """Whether a policy snapshot is taken after ``done`` of ``total`` episodes (every
        ``snapshot_every``-th before the last; the last is the saved final policy)."""
        return self.snapshot_every > 0 and 0 < done < total and done % self.snapshot_every == 0

    def due(self, done: int, total: int) -> bool:
        """Whether a trainer must stop after ``done`` episodes for an evaluation point or a snapshot."""
        return self.evaluates(done, total) or self.snapshots(done, total)

    def points(self, total: int) -> list[int]:
        """The training-episode counts after which evaluations happen, in order."""
        return [d for d in range(1, total + 1) if self.due(d, total)]


def segments(total: int, chunk: int, plan: Plan) -> list[tuple[int, int]]:
    """(first, count) pieces of ``total`` episodes for a compiled loop that returns to Python every
    ``chunk`` episodes and at each evaluation point (where it stops does not change what it computes)."""
    ends = sorted({*range(chunk, total, chunk), *plan.points(total), total})
    return [(start, end - start) for start, end in zip([0, *ends[:-1]], ends)]


def seeds(run_seed: int, m: int) -> list[int]:
    """The evaluation envs' reset seeds of a run: a stream of its own (``SeedSequence([seed, 2])``)."""
    return [int(s) for s in np.random.SeedSequence([run_seed, 2]).generate_state(m)]


def run_episodes(env_cfg, act: Callable[[np.ndarray], np.ndarray], run_seed: int, m: int,
                 for_env: Callable = lambda a: a, env_spec=None) -> dict[str, np.ndarray]:
    """m episodes of the env (``env_spec.make``; by default the spec of ``env_cfg``'s name), one per
    evaluation seed, stepped together; ``act(obs batch) -> actions batch`` is the deterministic
    policy; ``for_env`` turns one action into what ``env.step`` takes. Returns per-episode
    ``return``, ``length``, ``terminated``."""
    env_spec = env_spec or registry.spec(env_cfg.name)
    batch = GymBatch(lambda: env_spec.make(env_cfg), seeds(run_seed, m), for_env)
    try:
        everyone = np.arange(m)
        batch.reset(everyone)
        active = np.ones(m, dtype=bool)
        total, length, terminated = np.zeros(m), np.zeros(m, np.int64), np.zeros(m, dtype=bool)
        obs = batch.observe()
        while active.any():
            obs, reward, term, trunc = batch.step(act(obs), active)
            total += np.where(active, reward, 0.0)
            length += active
            ended = active & (term | trunc)
            terminated |= ended & term
            active &= ~ended
        return {"return": total, "length": length, "terminated": terminated}
    finally:
        batch.close()


class Recorder:
    """One run's evaluation points, in ``COLUMNS`` order (a ``Run``'s plan, budget, seed and env)."""

    def __init__(self, run):
        # A step budget (run.max_env_steps) has no last episode: its trainer adds the final ``point``.
        self.plan, self.run_seed = run.evaluation, run.seed
        self.total = run.episodes if run.max_env_steps is None else math.inf
        self.env, self.env_spec = run.env, run.env_spec
        self.rows: list[tuple] = []
        self.snapshots: dict[int, dict] = {}

    def due(self, done: int) -> bool:
        """``plan.due`` for this run's budget: an evaluation point or a snapshot after ``done`` episodes."""
        return self.plan.due(done, self.total)

    def record(self, done: int, env_steps: int, act: Callable[[np.ndarray], np.ndarray],
               for_env: Callable = lambda a: a, policy: Callable[[], dict] | None = None) -> None:
        """What is due after ``done`` training episodes (``env_steps`` steps): the m episodes of an
        evaluation point, and a snapshot of ``policy()`` (the learner's saved-policy content, taken
        as it is now; ``pba_bench.trainers.saved``)."""
        if self.plan.evaluates(done, self.total):
            self.point(done, env_steps, act, for_env)
        if policy is not None and self.plan.snapshots(done, self.total):
            self.snapshots[done] = policy()

    def point(self, done: int, env_steps: int, act: Callable[[np.ndarray], np.ndarray],
              for_env: Callable = lambda a: a) -> None:
        """An evaluation point now, after ``done`` episodes and ``env_steps`` steps: one due by env
        steps (``plan.steps_due``), or the one that ends a step-budget run whatever ``eval_every``
        says, as the RL Zoo evaluates."""
        out = run_episodes(self.env, act, self.run_seed, self.plan.episodes, for_env, self.env_spec)
        self.rows.append((done, env_steps, float(out["return"].mean()), float(out["return"].std()),
                          float(out["length"].mean()), float(out["terminated"].mean())))

    def table(self) -> dict[str, np.ndarray] | None:
        """The recorded points as columns (``episode``, ``env_steps`` int64), or None without evaluation."""
        if self.plan.every == 0 and not self.rows:
            return None
        cols = list(zip(*self.rows)) if self.rows else [[] for _ in COLUMNS]
        return {k: np.asarray(v, dtype=np.int64 if k in ("episode", "env_steps") else np.float64)
                for k, v in zip(COLUMNS, cols)}


def sampled_table_policy(probs: np.ndarray, rng: np.random.Generator) -> Callable[[np.ndarray], np.ndarray]:
    """Actions drawn from ``probs[obs]`` (one distribution per observation index) with ``rng``, by
    inverse CDF at one uniform per observation."""
    cum = np.cumsum(probs, axis=1)

    def act(obs: np.ndarray) -> np.ndarray:
        rows = cum[np.asarray(obs, np.int64).reshape(-1)]
        u = rng.random(len(rows))[:, None]
        return np.minimum((rows <= u * rows[:, -1:]).sum(axis=1), probs.shape[1] - 1)
    return act


def softmax_rows(table: np.ndarray, temperature: float = 1.0) -> np.ndarray:
    """softmax(table[o] / temperature) per row (``scipy.special.softmax``)."""
    from scipy.special import softmax

    return softmax(np.asarray(table, np.float64) / temperature, axis=1)


def greedy_table_policy(table: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """The argmax (first on ties) of a tabular trainer's table row per observation index."""
    best = np.argmax(table, axis=1)
    return lambda obs: best[np.asarray(obs, np.int64).reshape(-1)]
