"""Potential-based shaping for any Gymnasium agent, as reward wrappers.

    env = PotentialShaping(gym.make("MountainCarContinuous-v0"), mountain_car_pbrs, gamma=0.99)
    env = LookBackAdvice(env, mountain_car_pba, gamma=0.99)

Each adds F to the reward and keeps the env's own reward in ``info["env_reward"]`` (stacked
wrappers keep the innermost, i.e. the env's):

* ``PotentialShaping`` (PBRS):      F = gamma*phi(s') - phi(s), with phi(s') = 0 if s' is terminal;
* ``LookBackAdvice`` (look-back PBA, eq. 2): F = phi(s,a) - phi(s_-1,a_-1)/gamma, with
  phi(s_-1,a_-1) = 0 at an episode's first step.

The terms come from the trainers' own rule (``shaping.shaped_reward``, i.e. ``shaped_td``), so
the wrappers and the trainers give the same reward bit for bit (tested step by step). Any
learner may use them unchanged: PBRS keeps the optimal policy (Ng et al.), and look-back PBA
needs no correction in the learner (Prop. 3).

Look-ahead PBA cannot be a reward wrapper. Its F_t = gamma*phi(s',a') - phi(s,a) needs a', the
action the agent will take at s', which is chosen only after the wrapper has returned r_t; and
the actor must add phi(s_t,a_t) back into its TD error (eq. 3), a change to the learner's update,
not to the reward. It needs the learner's cooperation: a' drawn before the update and the
add-back, as in ``pba_bench.trainers`` (``scheme=ahead``).

Potentials are ``(obs, info) -> float`` (PBRS) and ``(obs, action, info) -> float`` (PBA); a
value that is not one finite number raises ``PotentialError`` at the step that produced it.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
from gymnasium.error import ResetNeeded

from pba_bench import shaping
from pba_bench.potentials import Potential


def _as_potential(fn: Callable | Potential, kind: str, wrapper: str) -> Potential:
    if isinstance(fn, Potential):
        return fn
    name = getattr(fn, "__qualname__", repr(fn))
    return Potential(path=f"{wrapper}({getattr(fn, '__module__', '?')}:{name})", kind=kind, fn=fn, key="")


def _check_gamma(gamma: float, wrapper: str) -> float:
    if not 0.0 < gamma <= 1.0:
        raise ValueError(f"{wrapper}: gamma={gamma} must lie in (0, 1]")
    return float(gamma)


class PotentialShaping(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """PBRS: reward r + gamma*phi(s') - phi(s); ``potential(obs, info) -> float``; phi(terminal) = 0."""

    def __init__(self, env: gym.Env, potential: Callable | Potential, gamma: float):
        gym.utils.RecordConstructorArgs.__init__(self, potential=potential, gamma=gamma)  # env specs can remake it
        gym.Wrapper.__init__(self, env)
        self.potential = _as_potential(potential, "state", "PotentialShaping")
        self.gamma = _check_gamma(gamma, "PotentialShaping")
        self._phi: float | None = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._phi = self.potential(obs, info)
        return obs, info

    def step(self, action):
        if self._phi is None:
            raise ResetNeeded("PotentialShaping: call reset() before step()")
        obs, reward, terminated, truncated, info = self.env.step(action)
        phi_next = 0.0 if terminated else self.potential(obs, info)
        shaped = shaping.shaped_reward(shaping.PBRS, reward, self.gamma, terminated, phi_s=self._phi,
                                       phi_next=phi_next)
        self._phi = None if terminated or truncated else phi_next
        return obs, shaped, terminated, truncated, {"env_reward": reward, **info}


class LookBackAdvice(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Look-back PBA: reward r + phi(s,a) - phi(s_-1,a_-1)/gamma; ``advice(obs, action, info) -> float``."""

    def __init__(self, env: gym.Env, advice: Callable | Potential, gamma: float):
        gym.utils.RecordConstructorArgs.__init__(self, advice=advice, gamma=gamma)
        gym.Wrapper.__init__(self, env)
        self.advice = _as_potential(advice, "action", "LookBackAdvice")
        self.gamma = _check_gamma(gamma, "LookBackAdvice")
        self._obs = self._info = None
        self._phi_prev = 0.0

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._obs, self._info, self._phi_prev = obs, info, 0.0
        return obs, info

    def step(self, action):
        if self._info is None:
            raise ResetNeeded("LookBackAdvice: call reset() before step()")
        phi_sa = self.advice(self._obs, self._info, action)
        obs, reward, terminated, truncated, info = self.env.step(action)
        shaped = shaping.shaped_reward(shaping.BACK, reward, self.gamma, terminated, phi_sa=phi_sa,
                                       phi_prev_sa=self._phi_prev)
        self._phi_prev = phi_sa
        self._obs, self._info = (None, None) if terminated or truncated else (obs, info)
        return obs, shaped, terminated, truncated, {"env_reward": reward, **info}
