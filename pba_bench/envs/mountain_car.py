"""A batched twin of gymnasium's ``MountainCarContinuous-v0``, bit for bit.

Gymnasium (the source of truth) mixes precisions: right after ``reset`` its state is float64
(``np.array([uniform(-0.6, -0.4), 0])``), after every step float32; ``force * power`` is float32
(NumPy 2 casts the Python float to the float32 operand), ``0.0025 * math.cos(3 * position)`` is
double, and comparisons of a float32 with a Python float happen in float32. ``_step`` replays
exactly that per agent, with a ``fresh`` flag for "first step after reset". Fed the same float32
action arrays and seeds, it returns the same observations, rewards and episode ends as gymnasium
(tests/test_mountain_car.py checks it bitwise, walls and goal included).

Reward: 100 on reaching the goal minus ``action_cost * a**2`` (gymnasium: 0.1; the paper writes 1).
"""

from __future__ import annotations

import math

import numba
import numpy as np

GYM_ID = "MountainCarContinuous-v0"
MAX_EPISODE_STEPS = 999
MIN_POSITION, MAX_POSITION, MAX_SPEED, GOAL_POSITION = -1.2, 0.6, 0.07, 0.45
POWER = 0.0015
GYM_ACTION_COST = 0.1
# Where a potential is evaluated before training (build.check): the valley floor at rest, near the
# goal moving right, at the left wall moving left; as the trainer passes them (float32 observation
# rows, float64 rows of one clipped action).
PROBE_OBS = np.array([[-0.5, 0.0], [0.4, 0.05], [MIN_POSITION, -MAX_SPEED]], dtype=np.float32)
PROBE_ACTIONS = np.array([[0.0], [1.0], [-1.0]])


def probe_potential(potential) -> None:
    """Evaluate a ``potentials.Potential`` at ``PROBE_OBS`` (and ``PROBE_ACTIONS``) as training would:
    ``PotentialError`` if it raises or returns anything but one finite number there."""
    potential.many(PROBE_OBS, PROBE_ACTIONS if potential.kind == "action" else None, {})


@numba.njit(cache=True)
def _step(pos, vel, fresh, action, action_cost, reward, terminated):
    f32 = np.float32
    for i in range(pos.shape[0]):
        a = action[i]
        push = a * f32(POWER)  # float32, as gymnasium's np.float32 * 0.0015
        if fresh[i]:  # float64 state straight after reset
            p = pos[i]
            v = vel[i]
            v = v + np.float64(push - f32(0.0025 * math.cos(3.0 * p)))
            if v > MAX_SPEED:
                v = MAX_SPEED
            if v < -MAX_SPEED:
                v = -MAX_SPEED
            p = p + v
            if p > MAX_POSITION:
                p = MAX_POSITION
            if p < MIN_POSITION:
                p = MIN_POSITION
            if p == MIN_POSITION and v < 0:
                v = 0.0
            done = p >= GOAL_POSITION and v >= 0.0
            pos[i] = f32(p)
            vel[i] = f32(v)
        else:  # float32 state, float32 arithmetic, float32 comparisons (own names: numba types per name)
            p32 = f32(pos[i])
            v32 = f32(vel[i])
            v32 = v32 + (push - f32(0.0025 * math.cos(np.float64(f32(3.0) * p32))))
            if v32 > f32(MAX_SPEED):
                v32 = f32(MAX_SPEED)
            if v32 < f32(-MAX_SPEED):
                v32 = f32(-MAX_SPEED)
            p32 = p32 + v32
            if p32 > f32(MAX_POSITION):
                p32 = f32(MAX_POSITION)
            if p32 < f32(MIN_POSITION):
                p32 = f32(MIN_POSITION)
            if p32 == f32(MIN_POSITION) and v32 < 0:
                v32 = f32(0.0)
            done = p32 >= f32(GOAL_POSITION) and v32 >= 0
            pos[i] = p32
            vel[i] = v32
        fresh[i] = False
        terminated[i] = done
        a64 = np.float64(a)
        reward[i] = (100.0 if done else 0.0) - a64 * a64 * action_cost


class BatchedMountainCar:
    """N independent continuous mountain cars stepped together; agent i's resets draw from its own
    ``np.random.default_rng(seeds[i])``, the stream ``gymnasium`` uses after ``reset(seed=seeds[i])``.

    ``step`` takes float32 actions already clipped to [-1, 1] and returns
    (obs float32 (N, 2), reward float64, terminated, truncated); it does not reset by itself.
    """

    def __init__(self, seeds: list[int], action_cost: float = GYM_ACTION_COST,
                 max_episode_steps: int = MAX_EPISODE_STEPS):
        self.n = len(seeds)
        self.rngs = [np.random.default_rng(int(s)) for s in seeds]
        self.action_cost = float(action_cost)
        self.max_episode_steps = int(max_episode_steps)
        self.pos = np.zeros(self.n)
        self.vel = np.zeros(self.n)
        self.fresh = np.ones(self.n, dtype=np.bool_)
        self.elapsed = np.zeros(self.n, dtype=np.int64)
        self._reward = np.zeros(self.n)
        self._terminated = np.zeros(self.n, dtype=np.bool_)

    def observe(self) -> np.ndarray:
        return np.stack([self.pos, self.vel], axis=1).astype(np.float32)

    def reset(self, agents) -> None:
        """Start a new episode for each agent index in ``agents``."""
        for i in np.atleast_1d(agents):
            self.pos[i] = self.rngs[i].uniform(low=-0.6, high=-0.4)
            self.vel[i] = 0.0
            self.fresh[i] = True
            self.elapsed[i] = 0

    def step(self, action: np.ndarray, active: np.ndarray | None = None):
        """Advance the agents in ``active`` (all by default); the others keep their state."""
        action = np.asarray(action, dtype=np.float32)
        if active is None or active.all():
            idx = slice(None)
        else:
            idx = np.flatnonzero(active)
        pos, vel, fresh = self.pos[idx], self.vel[idx], self.fresh[idx]
        reward, terminated = self._reward[idx].copy(), self._terminated[idx].copy()
        _step(pos, vel, fresh, action[idx], self.action_cost, reward, terminated)
        self.pos[idx], self.vel[idx], self.fresh[idx] = pos, vel, fresh
        self.elapsed[idx] += 1
        full_reward = np.zeros(self.n)
        full_term = np.zeros(self.n, dtype=np.bool_)
        full_reward[idx], full_term[idx] = reward, terminated
        truncated = (self.elapsed >= self.max_episode_steps) & ~full_term
        if active is not None:
            truncated &= active
        return self.observe(), full_reward, full_term, truncated
