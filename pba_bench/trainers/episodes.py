"""Episode bookkeeping every trainer shares: curve rows, ends of episodes, resets, retirement of
agents that finished their budget, evaluation points and progress.

- ``Progress``: ``on_progress(done)`` every tenth of a run's episodes and at its end;
- ``Lockstep``: N agents stepped together (the batched neural trainer and its torch baseline):
  per-agent returns, one curve row per finished episode, the env reset or the agent retired;
- ``EpisodeRecorder``/``make_recorded_env``: a gymnasium env wrapped with a scheme's shaping and an
  outermost recorder of one curve row per finished episode (Stable-Baselines3, a user's learner).
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

from pba_bench import potentials, schemes
from pba_bench.trainers import evaluation as evaluation_
from pba_bench.trainers.result import CURVE_COLUMNS, RunResult, curve_arrays, empty_curve
from pba_bench.trainers.spec import load


class Progress:
    """Calls ``on_progress(done)`` when ``done`` crosses a tenth of ``episodes`` (and at the end)."""

    def __init__(self, episodes: int, on_progress: Callable[[int], None] | None):
        self.episodes, self.on_progress = episodes, on_progress
        self.tenth = max(1, episodes // 10)
        self.reported = 0

    def update(self, done: int) -> None:
        """Report ``done`` episodes if a tenth (or the last episode) was reached since the last report."""
        if self.on_progress is not None and done > self.reported and \
                (done // self.tenth > self.reported // self.tenth or done == self.episodes):
            self.reported = done
            self.on_progress(done)


class Lockstep:
    """The episodes of N agents that step together for ``episodes`` episodes each.

    ``accumulate`` adds a step's rewards of the active agents; ``end_episodes`` writes a row for each
    agent whose episode ended, runs its due evaluation point, retires it after its last episode or
    resets its env, and returns the agents that restarted. ``results`` builds one ``RunResult`` each.
    """

    def __init__(self, n: int, episodes: int, stats, reset: Callable[[list[int]], None],
                 recorders: list[evaluation_.Recorder] | None = None, diagnostics: tuple[str, ...] = ()):
        """``reset(agents)`` restarts those agents' envs; ``recorders``: each agent's evaluation
        points; ``diagnostics``: the names of the per-step values ``accumulate`` gets (their
        per-episode means become each result's ``diagnostics``)."""
        self.n, self.episodes, self.stats, self.reset = n, episodes, stats, reset
        self.diag_columns = diagnostics
        self.diag_sums = np.zeros((n, len(diagnostics)))
        self.diag_rows: list[list[np.ndarray]] = [[] for _ in range(n)]
        self.diverged_at: list[dict | None] = [None] * n
        self.active = np.ones(n, dtype=bool)
        self.status = ["ok"] * n
        self.done = np.zeros(n, dtype=np.int64)
        self.steps_done = np.zeros(n, dtype=np.int64)
        self.curves = [empty_curve(CURVE_COLUMNS + stats.columns) for _ in range(n)]
        self.ep_ret, self.ep_shaped = np.zeros(n), np.zeros(n)
        self.recorders = recorders
        self.reported = 0
        self.on_retired: Callable[[int], None] | None = None  # called as each agent ends its last episode

    def diverge(self, bad: np.ndarray, elapsed: np.ndarray) -> None:
        """Stop the agents in ``bad`` with status ``diverged`` (their last finite parameters are kept),
        recording the episode and the step in it (``elapsed``, 1-based) of the failed update."""
        for i in np.flatnonzero(bad):
            self.status[i] = "diverged"
            self.diverged_at[i] = {"episode": int(self.done[i]) + 1, "step": int(elapsed[i])}
        self.active &= ~bad

    def accumulate(self, reward: np.ndarray, shaped: np.ndarray, obs2: np.ndarray, env_action: np.ndarray,
                   diag: np.ndarray | None = None) -> None:
        """Add a step's env and shaped rewards (and diagnostics, one row per agent) of the active
        agents; the env's own columns see the step."""
        np.add(self.ep_ret, reward, out=self.ep_ret, where=self.active)
        np.add(self.ep_shaped, shaped, out=self.ep_shaped, where=self.active)
        if diag is not None:
            np.add(self.diag_sums, diag, out=self.diag_sums, where=self.active[:, None])
        self.stats.step(obs2, env_action, self.active)

    def end_episodes(self, term: np.ndarray, trunc: np.ndarray, elapsed: np.ndarray,
                     evaluate: Callable[[int], tuple] | None = None) -> np.ndarray:
        """Close the episodes that ended this step; the mask of agents whose env was reset.

        ``evaluate(i) -> (act, for_env, policy)``: agent i's policy as it is now, for a due
        evaluation point or snapshot (``policy()``: its saved-policy content)."""
        ended = np.flatnonzero(self.active & (term | trunc))
        for i in ended:
            c = self.curves[i]
            length = int(elapsed[i])
            row = (self.ep_ret[i], self.ep_shaped[i], length, bool(term[i]), *self.stats.end(i, length))
            for column, value in zip(c, row):
                c[column].append(value)
            if self.diag_columns:
                self.diag_rows[i].append(self.diag_sums[i] / max(length, 1))
                self.diag_sums[i] = 0.0
            self.ep_ret[i] = self.ep_shaped[i] = 0.0
            self.done[i] += 1
            self.steps_done[i] += length
            recorder = self.recorders[i] if self.recorders else None
            if recorder is not None and evaluate is not None and recorder.due(int(self.done[i])):
                act, for_env, policy = evaluate(i)
                recorder.record(int(self.done[i]), int(self.steps_done[i]), act, for_env, policy)
            if self.done[i] >= self.episodes:
                self.active[i] = False
                if self.on_retired is not None:
                    self.on_retired(i)
            else:
                self.reset([i])
        restarted = np.zeros(self.n, dtype=bool)
        restarted[ended] = self.active[ended]
        return restarted

    def slowest_done(self) -> int | None:
        """Episodes done by every agent, when that grew since the last call (for progress), else None."""
        slowest = int(self.done.min())
        if slowest > self.reported:
            self.reported = slowest
            return slowest
        return None

    def result(self, i: int, params: dict) -> RunResult:
        """Agent i's ``RunResult`` as it stands (final once it is retired); ``params`` its parameters."""
        curve = curve_arrays(self.curves[i])
        table = self.recorders[i].table() if self.recorders else None
        diag = None
        if self.diag_columns:
            rows = np.array(self.diag_rows[i]).reshape(-1, len(self.diag_columns))
            diag = {k: rows[:, j] for j, k in enumerate(self.diag_columns)}
        return RunResult(curve=curve, env_steps=int(curve["length"].sum()), status=self.status[i],
                         params=params, evaluation=table, diagnostics=diag,
                         snapshots=self.recorders[i].snapshots if self.recorders else {},
                         diverged_at=self.diverged_at[i])

    def results(self, params: Callable[[int], dict]) -> list[RunResult]:
        """One ``RunResult`` per agent; ``params(i)`` its final parameters."""
        return [self.result(i, params(i)) for i in range(self.n)]


class EpisodeRecorder(gym.Wrapper):
    """Outermost wrapper: one curve row per finished episode (env return from ``info["env_reward"]``),
    with the env's own columns from its ``episode_stats``, and the episode's mean |F| in
    ``shaping_abs`` (its diagnostics)."""

    def __init__(self, env: gym.Env, stats_class: type):
        super().__init__(env)
        self.stats = stats_class(1)
        self.curve = empty_curve(CURVE_COLUMNS + stats_class.columns)
        self.shaping_abs: list[float] = []
        self._ep = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._ep = {"ret": 0.0, "shaped": 0.0, "t": 0, "abs_f": 0.0}
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        ep = self._ep
        env_reward = info.get("env_reward", reward)
        ep["ret"] += env_reward
        ep["shaped"] += reward
        ep["abs_f"] += abs(float(reward) - float(env_reward))
        ep["t"] += 1
        self.stats.step(np.asarray(obs)[None], np.asarray(action)[None], np.ones(1, dtype=bool))
        if terminated or truncated:
            row = (ep["ret"], ep["shaped"], ep["t"], bool(terminated), *self.stats.end(0, ep["t"]))
            for column, value in zip(self.curve, row):
                self.curve[column].append(value)
            self.shaping_abs.append(ep["abs_f"] / ep["t"])
        return obs, reward, terminated, truncated, info

    @property
    def episodes(self) -> int:
        return len(self.curve["length"])


def make_recorded_env(env_cfg, env_spec, scheme: potentials.Scheme, gamma: float) -> EpisodeRecorder:
    """The env of ``env_cfg`` (its spec's ``make``), shaped by ``scheme``'s reward wrapper (its
    ``SchemeSpec.wrapper``: pbrs, back; none for the others) at ``gamma``, under an ``EpisodeRecorder``."""
    env = env_spec.make(env_cfg)
    wrapper = schemes.spec(scheme.name).wrapper
    if wrapper is not None:
        env = load(wrapper)(env, scheme.potential, gamma)
    return EpisodeRecorder(env, env_spec.episode_stats)
