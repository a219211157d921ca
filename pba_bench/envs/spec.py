"""What an env module declares for the rest of pba-bench: one ``EnvSpec`` per config-group choice.

Runner, trainers, sweeper, report and SB3 code ask the spec and never branch on an env's name.
A new env is one module that defines a schema (a dataclass whose defaults are the YAML's) and an
``EnvSpec``, one entry in ``pba_bench.envs.registry.ENVS``, and one ``conf/env/<name>.yaml``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from pba_bench.config import Plain


class NoStats:
    """Extra curve columns of an env (none here): accumulated per agent over an episode.

    ``step(obs2, action, active)`` takes the batch's next observations and env actions after
    every step; ``end(i, length)`` returns agent i's values for its finished episode (in
    ``columns`` order) and starts its next episode.
    """

    columns: tuple[str, ...] = ()

    def __init__(self, n: int):
        self.n = n

    def step(self, obs2: np.ndarray, action: np.ndarray, active: np.ndarray) -> None:
        pass

    def end(self, i: int, length: int) -> tuple:
        return ()


@dataclass(frozen=True)
class GridLayout:
    """A finite env drawn as a grid (``pba-bench-eval --policy-map``): ``obs_of_cell[y, x]`` the
    observation index the agent sees in cell (x, y) (-1: no state there); ``marks`` cells by what
    they are ("puddle", "start", "goal", "aliased" ...); ``moves[a]`` the (dx, dy) arrow of action
    a, or None for an action drawn as its name's initial (the gridworld's jump); ``action_names``."""

    obs_of_cell: np.ndarray
    marks: dict[str, tuple[tuple[int, int], ...]]
    moves: tuple[tuple[int, int] | None, ...]
    action_names: tuple[str, ...]


def no_checks(cfg: Plain) -> None:
    """An env without keys of its own to check."""


@dataclass(frozen=True)
class EnvSpec:
    """An env's contract. Required: ``name``, ``schema``, ``make``, ``convergence``.

    - ``make(env_cfg, render_mode=None) -> gymnasium.Env`` with the config's time limit (the plain
      loops, SB3, the generic batched trainer, the env's spaces; ``render_mode="rgb_array"`` for
      ``pba-bench-eval --video``);
    - ``convergence(env_cfg, curve) -> dict`` with ``converged`` (True, False, or None when the env
      has no rule) and ``episodes_to_converge``, plus any fields of the rule (``j_star`` ...);
    - ``validate(cfg)``: ``ConfigError`` for the env's own keys and env-dependent combinations;
    - ``episode_stats``: a ``NoStats``-like class for extra curve columns;
    - ``scale_observation(obs) -> float64``: what neural trainers read (default: the rule of
      ``pba_bench.trainers.spaces``);
    - ``batched_twin(env_cfg, seeds)``: a compiled N-agent twin of ``make`` (bit for bit), which
      the batched trainer steps instead of N gymnasium envs;
    - ``tabular_model(env_cfg)``: a ``pba_bench.envs.tabular.OutcomeModel`` the compiled tabular
      loops replay gymnasium's sampling with, or None for this config (the plain loop then);
    - ``tabulate(potential, env_cfg) -> (phi_s, phi_sa)`` over the model's states;
    - ``probe(potential, env_cfg)``: evaluate a potential where training first will (default: at
      a reset observation);
    - ``exact_analysis(env_cfg) -> dict``: ``experiment=exact``;
    - ``first_advice_action``: the action a whose phi(s_0, a) ``scheme.lookback_start=start_up``
      takes for phi(s_-1, a_-1) (the gridworld's up); None: the option is not offered;
    - ``termination_is_success``: an episode ends by termination only at the goal (the paper's
      envs), so ``reached_goal`` (terminated) reads as success; False: it may be failure
      (CartPole's pole falls, FrozenLake's holes);
    - ``grid(env_cfg) -> GridLayout``: the env as a grid, for policy maps; None: not a grid.
    """

    name: str
    schema: type
    make: Callable[[Any], Any]
    convergence: Callable[[Any, dict], dict]
    validate: Callable[[Any], None] = no_checks
    episode_stats: type = NoStats
    scale_observation: Callable[[np.ndarray], np.ndarray] | None = None
    batched_twin: Callable[[Any, list[int]], Any] | None = None
    tabular_model: Callable[[Any], Any] | None = None
    tabulate: Callable[[Any, Any], tuple[np.ndarray, np.ndarray]] | None = None
    probe: Callable[[Any, Any], None] | None = None
    exact_analysis: Callable[[Any], dict] | None = None
    first_advice_action: int | None = None
    termination_is_success: bool = True
    grid: Callable[[Any], GridLayout] | None = None
