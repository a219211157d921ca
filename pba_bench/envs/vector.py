"""N gymnasium envs stepped in lockstep, one per agent of a batch, each with its own seed.

The interface the batched trainer steps (mountain car's compiled twin has the same one):
``reset(agents)`` starts a new episode for those agents (the first with ``reset(seed=seed)``,
later ones with ``reset()``, gymnasium's convention); ``observe()`` is the current observations;
``step(actions, active)`` advances the active agents only and returns (next observations, reward
float64, terminated, truncated) over all agents; ``infos`` holds each agent's current info dict
(None for a twin whose infos are all empty); ``elapsed`` the steps of each current episode.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


class GymBatch:
    """One ``make()`` env per seed; ``for_env(action)`` turns a row of ``actions`` into what ``step`` takes."""

    def __init__(self, make: Callable[[], object], seeds: list[int], for_env: Callable = lambda a: a):
        self.envs = [make() for _ in seeds]
        self.seeds = [int(s) for s in seeds]
        self.n = len(seeds)
        self.for_env = for_env
        space = self.envs[0].observation_space
        self.obs = np.zeros((self.n, *space.shape), dtype=space.dtype)
        self.infos: list[dict] = [{} for _ in seeds]
        self.elapsed = np.zeros(self.n, dtype=np.int64)
        self._seeded = np.zeros(self.n, dtype=bool)

    def reset(self, agents) -> None:
        for i in np.atleast_1d(agents):
            obs, info = self.envs[i].reset(seed=None if self._seeded[i] else self.seeds[i])
            self._seeded[i] = True
            self.obs[i] = obs
            self.infos[i] = info
            self.elapsed[i] = 0

    def observe(self) -> np.ndarray:
        return self.obs.copy()

    def step(self, actions: np.ndarray, active: np.ndarray):
        reward = np.zeros(self.n)
        terminated = np.zeros(self.n, dtype=bool)
        truncated = np.zeros(self.n, dtype=bool)
        for i in np.flatnonzero(active):
            obs, r, term, trunc, info = self.envs[i].step(self.for_env(actions[i]))
            self.obs[i] = obs
            self.infos[i] = info
            reward[i], terminated[i], truncated[i] = r, term, trunc and not term
            self.elapsed[i] += 1
        return self.obs.copy(), reward, terminated, truncated

    def close(self) -> None:
        for env in self.envs:
            env.close()
