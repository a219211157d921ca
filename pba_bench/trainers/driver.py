"""The tabular learners' outer loop, written once: segments, evaluation points, snapshots, progress,
diagnostics and the ``RunResult``.

A tabular learner (``trainers/ac_tabular``, ``soft_q``, ``td_control``) hands ``train`` a
``TabularLearner``: its tables and a ``segment(first, count, curve, sums)`` that trains episodes
``first .. first + count - 1`` in place, either its compiled loop over the env's outcome model or
its plain reference over ``gymnasium.make``. The driver cuts the run into segments that end every
``ceil(episodes / CHUNKS)`` episodes and at every evaluation point (``evaluation.segments``: where
a segment stops changes nothing it computes), records what is due after each, reports progress,
and builds the result. Both implementations of a learner therefore share every line around their
loop, and a learner is its init, its segment, its tables and its saved policy.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from pba_bench.trainers import diagnostics, evaluation as evaluation_
from pba_bench.trainers.result import RunResult, zero_curve
from pba_bench.trainers.run import Run

CHUNKS = 100  # progress granularity: a run's loop returns to Python at least this often (and at evaluation points)


class TabularLearner(Protocol):
    """What ``train`` drives. ``extra_columns``: int64 curve columns the segment fills beyond
    ``result.CURVE_COLUMNS``; ``acting(done)``: the table whose first argmax per observation is the
    greedy policy after ``done`` episodes; ``params(done)``: the saved-policy content then (copies);
    ``finish()``: extra entries of the final ``params`` (recorded updates), closing what it opened;
    ``diagnostics(sums, curve)``: the per-episode diagnostics columns, or None."""

    extra_columns: tuple[str, ...]

    def segment(self, first: int, count: int, curve: dict[str, np.ndarray], sums: np.ndarray) -> None: ...

    def acting(self, done: int) -> np.ndarray: ...

    def params(self, done: int) -> dict: ...

    def finish(self) -> dict: ...

    def diagnostics(self, sums: np.ndarray, curve: dict[str, np.ndarray]) -> dict[str, np.ndarray] | None: ...


def chunk(episodes: int) -> int:
    """Episodes per segment between progress reports: ceil(episodes / CHUNKS), at least 1."""
    return max(1, -(-episodes // CHUNKS))


def train(run: Run, learner: TabularLearner, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """Train ``run.episodes`` episodes of ``learner`` in segments; one curve row per episode.

    After each segment ending at ``done`` episodes: the evaluation point or snapshot due then
    (``Recorder``: the greedy policy of ``learner.acting(done)``, the snapshot ``learner.params(done)``),
    then ``on_progress(done)``."""
    episodes = run.episodes
    curve = zero_curve(episodes)
    for column in learner.extra_columns:
        curve[column] = np.zeros(episodes, np.int64)
    recorder = evaluation_.Recorder(run)
    sums = diagnostics.zeros(episodes, run.evaluation.diagnostics)
    for first, count in evaluation_.segments(episodes, chunk(episodes), recorder.plan):
        learner.segment(first, count, curve, sums)
        done = first + count
        if recorder.due(done):
            recorder.record(done, int(curve["length"][:done].sum()),
                            evaluation_.greedy_table_policy(learner.acting(done)),
                            policy=lambda: learner.params(done))
        if on_progress is not None:
            on_progress(done)
    params = {**learner.params(episodes), **learner.finish()}
    return RunResult(curve=curve, env_steps=int(curve["length"].sum()), params=params, evaluation=recorder.table(),
                     extra_columns=tuple(learner.extra_columns), diagnostics=learner.diagnostics(sums, curve),
                     snapshots=recorder.snapshots)
