"""How the neural trainers read an env's spaces: what the networks see, emit and sample.

Observations: ``Discrete(n)`` one-hot; ``Box`` of any shape flattened, each dimension with finite
bounds mapped affinely onto [-1, 1], each unbounded one (either bound infinite) passed through as
it is (CartPole's velocities are O(1); an env whose unbounded values are not should give its
spec a ``scale_observation``). An env's spec may replace the rule (mountain car keeps its own).

Actions: ``Discrete(n)`` -> a categorical policy over n logits, sampled by inverse CDF with one
uniform draw; ``Box`` -> a diagonal Gaussian (d means, then d standard deviations, softplus +
1e-5), sampled as mean + std * eps with d standard normals; the env runs the sample clipped to
the bounds, the log-prob is of the unclipped sample, potentials see the clipped action.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

SUPPORTED = "Box or Discrete observations and Box or Discrete actions"


def observation_encoder(space, custom: Callable | None = None) -> tuple[Callable[[np.ndarray], np.ndarray], int]:
    """(encode, width): ``encode`` maps a batch of observations (k, *shape) to float64 (k, width)."""
    if isinstance(space, spaces.Discrete):
        n, start = int(space.n), int(space.start)

        def one_hot(obs):
            out = np.zeros((len(obs), n))
            out[np.arange(len(obs)), np.asarray(obs, np.int64).reshape(-1) - start] = 1.0
            return out

        return one_hot, n
    if not isinstance(space, spaces.Box):
        raise ValueError(f"observation space {space} is not supported: {SUPPORTED}")
    width = int(np.prod(space.shape))
    if custom is not None:
        return (lambda obs: np.asarray(custom(obs), np.float64).reshape(len(obs), width)), width
    low, high = (np.asarray(b, np.float64).reshape(-1) for b in (space.low, space.high))
    bounded = np.isfinite(low) & np.isfinite(high)
    low, high = np.where(bounded, low, 0.0), np.where(bounded, high, 0.0)  # no inf - inf
    center = (low + high) / 2
    half = np.where(high > low, (high - low) / 2, 1.0)

    def affine(obs):
        return (np.asarray(obs, np.float64).reshape(len(obs), width) - center) / half

    return affine, width


@dataclass(frozen=True)
class ActionHead:
    """The policy's output layer for an action space: ``categorical`` over ``n`` actions, or a
    ``gaussian`` over ``n`` dimensions with bounds ``low``/``high`` (float64) and the env's dtype."""

    kind: str
    n: int
    shape: tuple[int, ...] = ()
    low: np.ndarray | None = None
    high: np.ndarray | None = None
    dtype: type = np.int64

    @property
    def width(self) -> int:
        """Network outputs: n logits, or n means and n standard deviations."""
        return self.n if self.kind == "categorical" else 2 * self.n

    def env_actions(self, sample: np.ndarray) -> np.ndarray:
        """What the env runs for policy samples (k, n) or (k,): clipped to the bounds, the env's dtype."""
        if self.kind == "categorical":
            return np.asarray(sample, np.int64)
        return np.asarray(sample, np.float64).clip(self.low, self.high).astype(self.dtype)

    def for_potentials(self, env_actions: np.ndarray) -> np.ndarray:
        """Env actions as potentials see them: ints, or the clipped Box actions in float64."""
        return env_actions if self.kind == "categorical" else np.asarray(env_actions).astype(np.float64)

    def for_env(self, action: np.ndarray):
        """One agent's env action in the form ``env.step`` takes (an int, or an array of the space's shape)."""
        return int(action) if self.kind == "categorical" else np.asarray(action).reshape(self.shape)


def action_head(space) -> ActionHead:
    """The ``ActionHead`` of an action space; ``ValueError`` for any other kind of space."""
    if isinstance(space, spaces.Discrete):
        if int(space.start) != 0:
            raise ValueError(f"action space {space} is not supported: Discrete actions must start at 0")
        return ActionHead("categorical", int(space.n))
    if isinstance(space, spaces.Box):
        return ActionHead("gaussian", int(np.prod(space.shape)), tuple(space.shape),
                          np.asarray(space.low, np.float64).reshape(-1), np.asarray(space.high, np.float64).reshape(-1),
                          space.dtype.type)
    raise ValueError(f"action space {space} is not supported: {SUPPORTED}")
