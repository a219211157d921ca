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
from dataclasses import dataclass

import gymnasium as gym
import numba
import numpy as np

from pba_bench import metrics
from pba_bench.config import Plain, finite, require
from pba_bench.envs.spec import EnvSpec, NoStats



@dataclass
class MountainCarConfig:
    """``env=mountain_car``: gymnasium's continuous mountain car (conf/env/mountain_car.yaml)."""

    name: str = "mountain_car"
    action_cost: float = 0.1  # reward = 100 * reached_goal - action_cost * a**2 (gymnasium: 0.1)
    max_episode_steps: int = 999  # gymnasium's time limit
    default_episodes: int = 250
    converge_window: int = 10  # converged: the goal reached in >= converge_min_successes ...
    converge_min_successes: int = 8  # ... of the last converge_window episodes (and from then on)
    state_potential: str | None = "pba_bench.paper_potentials:mountain_car_pbrs"  # the env's built-in potentials
    action_potential: str | None = "pba_bench.paper_potentials:mountain_car_pba"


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


@numba.njit(cache=True, inline="always")
def _advance(i, pos, vel, fresh, action, action_cost, reward, terminated):
    """One agent's gymnasium step, in gymnasium's float32/float64 mixture."""
    f32 = np.float32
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


@numba.njit(cache=True)
def _step_active(pos, vel, fresh, elapsed, action, active, action_cost, max_steps, obs, reward, terminated,
                 truncated):
    """Step the agents in ``active`` (the others keep their state, reward 0), count their steps,
    flag truncation at ``max_steps`` and write every agent's float32 observation, in one call."""
    for i in range(pos.shape[0]):
        reward[i], terminated[i], truncated[i] = 0.0, False, False
        if active[i]:
            _advance(i, pos, vel, fresh, action, action_cost, reward, terminated)
            elapsed[i] += 1
            truncated[i] = elapsed[i] >= max_steps and not terminated[i]
        obs[i, 0] = np.float32(pos[i])
        obs[i, 1] = np.float32(vel[i])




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
        self._obs = np.zeros((self.n, 2), dtype=np.float32)

    def observe(self) -> np.ndarray:
        """Every agent's observation (float32 (N, 2)): position, velocity."""
        return self._obs.copy()

    def reset(self, agents) -> None:
        """Start a new episode for each agent index in ``agents``."""
        for i in np.atleast_1d(agents):
            self.pos[i] = self.rngs[i].uniform(low=-0.6, high=-0.4)
            self.vel[i] = 0.0
            self.fresh[i] = True
            self.elapsed[i] = 0
            self._obs[i] = self.pos[i], 0.0

    infos = None  # gymnasium's info is {} at every step

    def step(self, action: np.ndarray, active: np.ndarray | None = None):
        """Advance the agents in ``active`` (all by default); the others keep their state.

        ``action``: (N,) or (N, 1) float32, already clipped."""
        action = np.asarray(action, dtype=np.float32).reshape(self.n)
        active = np.ones(self.n, dtype=np.bool_) if active is None else np.asarray(active, dtype=np.bool_)
        obs, reward = np.empty((self.n, 2), dtype=np.float32), np.empty(self.n)
        terminated, truncated = np.empty(self.n, dtype=np.bool_), np.empty(self.n, dtype=np.bool_)
        _step_active(self.pos, self.vel, self.fresh, self.elapsed, action, active, self.action_cost,
                     self.max_episode_steps, obs, reward, terminated, truncated)
        self._obs = obs
        return obs.copy(), reward, terminated, truncated


class ActionCost(gym.Wrapper):
    """Gymnasium's env with another action cost: reward 100 at the goal - cost * a**2 (the twin's formula)."""

    def __init__(self, env: gym.Env, cost: float):
        super().__init__(env)
        self.cost = float(cost)

    def step(self, action):
        obs, _, terminated, truncated, info = self.env.step(action)
        a = float(np.asarray(action, np.float32).reshape(-1)[0])
        return obs, (100.0 if terminated else 0.0) - a ** 2 * self.cost, terminated, truncated, info


def make(env_cfg, render_mode: str | None = None) -> gym.Env:
    """``gymnasium.make("MountainCarContinuous-v0")`` with the config's time limit and action cost."""
    env = gym.make(GYM_ID, max_episode_steps=env_cfg.max_episode_steps, render_mode=render_mode)
    return env if env_cfg.action_cost == GYM_ACTION_COST else ActionCost(env, env_cfg.action_cost)


def scale_observation(obs: np.ndarray) -> np.ndarray:
    """Position [-1.2, 0.6] and velocity [-0.07, 0.07] mapped to about [-1, 1] (float64)."""
    obs = np.asarray(obs, np.float64)
    out = np.empty(obs.shape)  # into one array, column by column: np.stack costs more than the arithmetic
    np.add(obs[..., 0], 0.3, out=out[..., 0])
    np.divide(out[..., 0], 0.9, out=out[..., 0])
    np.divide(obs[..., 1], MAX_SPEED, out=out[..., 1])
    return out


class MotionStats(NoStats):
    """Per episode: the highest position reached and the mean |action| (what tells a car that
    never tried from one that pushed and failed)."""

    columns = ("max_position", "mean_abs_action")

    def __init__(self, n: int):
        super().__init__(n)
        self.max_pos, self.abs_a = np.full(n, -np.inf), np.zeros(n)

    def step(self, obs2, action, active):
        np.maximum(self.max_pos, obs2[:, 0], out=self.max_pos, where=active)
        np.add(self.abs_a, np.abs(np.asarray(action).reshape(self.n)), out=self.abs_a, where=active)

    def end(self, i, length):
        out = (float(self.max_pos[i]), self.abs_a[i] / length)
        self.max_pos[i], self.abs_a[i] = -np.inf, 0.0
        return out


def convergence(env_cfg, curve: dict) -> dict:
    """Table 1's rule: the goal reached in >= converge_min_successes of every trailing
    converge_window episodes, to the end."""
    n = metrics.episodes_to_converge_by_successes(curve["reached_goal"], env_cfg.converge_window,
                                                  env_cfg.converge_min_successes)
    return {"converged": n is not None, "episodes_to_converge": n}


def validate(cfg: Plain) -> None:
    """``ConfigError`` for mountain car's keys."""
    e = cfg.env
    require(finite(e.action_cost) and e.action_cost >= 0, "env.action_cost", e.action_cost, "a finite cost >= 0")
    require(e.max_episode_steps >= 1, "env.max_episode_steps", e.max_episode_steps, "an integer >= 1")
    require(e.converge_window >= 1, "env.converge_window", e.converge_window, "an integer >= 1")
    require(1 <= e.converge_min_successes <= e.converge_window, "env.converge_min_successes",
            e.converge_min_successes, f"an integer in [1, env.converge_window={e.converge_window}]")


SPEC = EnvSpec(name="mountain_car", schema=MountainCarConfig, make=make, convergence=convergence, validate=validate,
               episode_stats=MotionStats, scale_observation=scale_observation,
               batched_twin=lambda env_cfg, seeds: BatchedMountainCar(seeds, env_cfg.action_cost,
                                                                      env_cfg.max_episode_steps),
               probe=lambda potential, env_cfg: probe_potential(potential))
