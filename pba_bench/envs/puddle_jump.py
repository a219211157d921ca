"""The puddle-jump gridworld of the paper (Sec. V-A), and its exact model.

State (x, y) on a 10x10 grid, state index ``10*y + x``. Start (0, 0), goal (9, 9), terminal.
Actions, in this order: up (y+1), down (y-1), left (x-1), right (x+1), jump.
Row 2 is a puddle. With ``puddle="block"`` (default) walking into it leaves the agent in place,
like walking off the grid; with ``puddle="restart"`` (the authors' notebook) it sends the agent
back to the start. A jump in row 1 lands in row 3 (same x) with probability ``p_jump``, a jump in
row 3 lands in row 1 likewise; otherwise, and for a jump anywhere else, the agent stays.
Reward -0.05 for every action; the action that reaches the goal gets ``goal_reward`` instead
(default 999.95 = -0.05 + 1000, the paper's text; the notebook gives 1000).
With ``alias=True`` the true cell ``aliased_cell`` is observed as its mirror image: (8, 9) as
(9, 8) by default, (9, 8) as (8, 9) in the authors' notebook. These are the paper's two
indistinguishable states.

Everything about the grid is defined here once: the geometry tables that ``step`` uses are the
same tables the compiled trainers and the exact model use.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import gymnasium as gym
import numba
import numpy as np

from pba_bench import potentials
from pba_bench.config import PUDDLE_MODES

SIZE = 10
N_STATES = SIZE * SIZE
N_ACTIONS = 5
UP, DOWN, LEFT, RIGHT, JUMP = range(N_ACTIONS)
ACTION_NAMES = ("up", "down", "left", "right", "jump")
START = (0, 0)
GOAL = (9, 9)
PUDDLE_ROW = 2
ALIASED_CELL = (8, 9)  # observed as ...
ALIAS_TARGET = (9, 8)  # ... this cell's index (by default; ``aliased_cell`` may swap them)
ALIAS_PAIRS = {(8, 9): (9, 8), (9, 8): (8, 9)}  # aliased_cell -> the cell whose observation it gets
STEP_REWARD = -0.05
GOAL_REWARD = 1000.0
GOAL_STEP_REWARD = STEP_REWARD + GOAL_REWARD  # 999.95: "-0.05 for each action, +1000 for reaching G"


def state_index(x: int, y: int) -> int:
    """Index of cell (x, y): ``10*y + x``."""
    return SIZE * y + x


def cell(index: int) -> tuple[int, int]:
    """Cell (x, y) of a state index."""
    return index % SIZE, index // SIZE


def _destination(x: int, y: int, action: int, puddle: str) -> tuple[tuple[int, int], bool]:
    """Cell reached if ``action`` succeeds from (x, y), and whether success is random."""
    if action == JUMP:
        if y == PUDDLE_ROW - 1:
            return (x, PUDDLE_ROW + 1), True
        if y == PUDDLE_ROW + 1:
            return (x, PUDDLE_ROW - 1), True
        return (x, y), False
    dx, dy = {UP: (0, 1), DOWN: (0, -1), LEFT: (-1, 0), RIGHT: (1, 0)}[action]
    nx, ny = x + dx, y + dy
    if not (0 <= nx < SIZE and 0 <= ny < SIZE):
        return (x, y), False
    if ny == PUDDLE_ROW:
        return (START if puddle == "restart" else (x, y)), False
    return (nx, ny), False


@functools.cache
def geometry(puddle: str = "block") -> tuple[np.ndarray, np.ndarray]:
    """(target, random_jump) tables of a puddle mode, read-only.

    target[s, a]: the state reached when action a succeeds in s; random_jump[s, a]: success is a
    Bernoulli(p_jump) draw (a jump from row 1 or 3). Every other move is deterministic.
    """
    if puddle not in PUDDLE_MODES:
        raise ValueError(f"puddle={puddle!r} must be one of {PUDDLE_MODES}")
    target = np.empty((N_STATES, N_ACTIONS), dtype=np.int64)
    random_jump = np.zeros((N_STATES, N_ACTIONS), dtype=np.bool_)
    for s in range(N_STATES):
        for a in range(N_ACTIONS):
            dest, is_random = _destination(*cell(s), a, puddle)
            target[s, a] = state_index(*dest)
            random_jump[s, a] = is_random
    target.flags.writeable = False
    random_jump.flags.writeable = False
    return target, random_jump


TARGET, RANDOM_JUMP = geometry("block")  # the default tables (what the paper's PBA measures "closer" on)
GOAL_STATE = state_index(*GOAL)
START_STATE = state_index(*START)


@numba.njit(cache=True)
def transition(s, a, rng, p_jump, target, random_jump, goal_reward):
    """(next state, reward, terminated) for action ``a`` in state ``s`` on ``geometry`` tables.

    Draws ``rng.random()`` exactly once for a jump from row 1 or 3 and never otherwise: every
    consumer (the gymnasium ``step``, the compiled trainers) shares this one stream discipline.
    """
    s2 = target[s, a]
    if random_jump[s, a] and not rng.random() < p_jump:
        s2 = s
    terminated = s2 == GOAL_STATE
    reward = goal_reward if terminated else STEP_REWARD
    return s2, reward, terminated


def observation_map(alias: bool, aliased_cell: tuple[int, int] = ALIASED_CELL) -> np.ndarray:
    """Observation index of every state: the identity, except ``aliased_cell`` -> index of its
    mirror cell if ``alias`` ((8,9) -> (9,8) by default)."""
    aliased_cell = tuple(aliased_cell)
    if aliased_cell not in ALIAS_PAIRS:
        raise ValueError(f"aliased_cell={aliased_cell} must be one of {sorted(ALIAS_PAIRS)}")
    obs = np.arange(N_STATES, dtype=np.int64)
    if alias:
        obs[state_index(*aliased_cell)] = state_index(*ALIAS_PAIRS[aliased_cell])
    obs.flags.writeable = False
    return obs


@dataclass(frozen=True)
class Layout:
    """The gridworld's options besides ``p_jump``: what it does and what the agent observes.

    Defaults are the paper's text where it speaks (the goal step's reward) and this repo's
    choices where it is silent (the puddle blocks; (8,9) is the aliased cell).
    """

    alias: bool = True
    puddle: str = "block"
    aliased_cell: tuple[int, int] = ALIASED_CELL
    goal_reward: float = GOAL_STEP_REWARD

    @classmethod
    def of(cls, env_cfg) -> Layout:
        """The layout of an ``env=puddle_jump`` config (or of anything with those attributes)."""
        return cls(bool(env_cfg.alias), str(env_cfg.puddle), tuple(int(v) for v in env_cfg.aliased_cell),
                   float(env_cfg.goal_reward))

    @property
    def observed_twin(self) -> tuple[int, int]:
        """The cell whose observation the aliased cell shares."""
        return ALIAS_PAIRS[self.aliased_cell]

    def tables(self) -> tuple[np.ndarray, np.ndarray]:
        """(target, random_jump) of this layout's puddle mode (see ``geometry``)."""
        return geometry(self.puddle)

    def obs_of_state(self) -> np.ndarray:
        """The observation index of every state (see ``observation_map``)."""
        return observation_map(self.alias, self.aliased_cell)

    def env_kwargs(self) -> dict:
        """Keyword arguments of ``PuddleJumpEnv`` / ``gymnasium.make`` (besides ``p_jump``)."""
        return {"alias": self.alias, "puddle": self.puddle, "aliased_cell": self.aliased_cell,
                "goal_reward": self.goal_reward}


@dataclass(frozen=True)
class PuddleJumpModel:
    """Exact model: ``P[s, a, s']``, expected reward ``R[s, a]``, observation of each state.

    The goal is absorbing in ``P`` with zero reward, and is listed in ``terminal``.
    """

    P: np.ndarray
    R: np.ndarray
    obs_of_state: np.ndarray
    start: int
    terminal: tuple[int, ...]

    @property
    def n_obs(self) -> int:
        return N_STATES


def exact_model(p_jump: float, alias: bool = True, layout: Layout | None = None) -> PuddleJumpModel:
    """The puddle-jump MDP as arrays, built from the same tables as ``PuddleJumpEnv.step``.

    ``layout`` gives the other options (default ``Layout()``); ``alias`` overrides its alias flag.
    """
    layout = Layout(alias=alias) if layout is None else Layout(alias, layout.puddle, layout.aliased_cell,
                                                                layout.goal_reward)
    target, random_jump = layout.tables()
    P = np.zeros((N_STATES, N_ACTIONS, N_STATES))
    for s in range(N_STATES):
        for a in range(N_ACTIONS):
            t = target[s, a]
            if random_jump[s, a]:
                P[s, a, t] += p_jump
                P[s, a, s] += 1.0 - p_jump
            else:
                P[s, a, t] = 1.0
    P[GOAL_STATE] = 0.0
    P[GOAL_STATE, :, GOAL_STATE] = 1.0
    R = STEP_REWARD + (layout.goal_reward - STEP_REWARD) * P[:, :, GOAL_STATE]
    R[GOAL_STATE] = 0.0
    return PuddleJumpModel(P, R, layout.obs_of_state(), START_STATE, (GOAL_STATE,))


class PuddleJumpEnv(gym.Env):
    """Gymnasium env ``pba_bench/PuddleJump-v0``: observation ``Discrete(100)``, actions ``Discrete(5)``.

    ``info["state"]`` holds the true (x, y); ``reset(options={"state": (x, y)})`` starts elsewhere
    (any cell but the goal and the puddle). Time limits come from gymnasium's ``TimeLimit``.
    """

    metadata = {"render_modes": []}

    def __init__(self, p_jump: float = 0.2, alias: bool = True, puddle: str = "block",
                 aliased_cell: tuple[int, int] = ALIASED_CELL, goal_reward: float = GOAL_STEP_REWARD):
        if not 0.0 <= p_jump <= 1.0:
            raise ValueError(f"p_jump={p_jump} must lie in [0, 1]")
        self.p_jump = float(p_jump)
        self.layout = Layout(bool(alias), puddle, tuple(aliased_cell), float(goal_reward))
        self.alias = self.layout.alias
        self.observation_space = gym.spaces.Discrete(N_STATES)
        self.action_space = gym.spaces.Discrete(N_ACTIONS)
        self._obs_of_state = self.layout.obs_of_state()
        self._target, self._random_jump = self.layout.tables()
        self._state = START_STATE

    def model(self) -> PuddleJumpModel:
        """This env's exact model (see ``exact_model``)."""
        return exact_model(self.p_jump, self.alias, self.layout)

    def _observe(self) -> tuple[np.int64, dict]:
        return np.int64(self._obs_of_state[self._state]), {"state": cell(self._state)}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        start = START
        if options and "state" in options:
            start = tuple(int(v) for v in options["state"])
            x, y = start
            if not (0 <= x < SIZE and 0 <= y < SIZE) or y == PUDDLE_ROW or start == GOAL:
                raise ValueError(f"start state {start} must be a grid cell off the puddle row and not the goal")
        self._state = state_index(*start)
        return self._observe()

    def step(self, action):
        next_state, reward, terminated = transition.py_func(self._state, int(action), self.np_random, self.p_jump,
                                                            self._target, self._random_jump, self.layout.goal_reward)
        self._state = int(next_state)
        obs, info = self._observe()
        return obs, float(reward), bool(terminated), False, info


@functools.lru_cache(maxsize=256)  # a sweep probes, then trains, many runs of one potential
def potential_tables(potential: potentials.Potential | None, alias: bool,
                     aliased_cell: tuple[int, int] = ALIASED_CELL) -> tuple[np.ndarray, np.ndarray]:
    """Tabulate a gridworld potential over true states: (phi_s[s], phi_sa[s, a]), read-only.

    The gridworld is finite and its potential depends on (obs, state[, action]) only, so one
    call per entry here is exact and lets the compiled loops index arrays. The goal (terminal)
    and the puddle cells (never occupied) stay 0, and are never passed to the function; the
    other table (the one the scheme does not read) is all 0.
    """
    phi_s = np.zeros(N_STATES)
    phi_sa = np.zeros((N_STATES, N_ACTIONS))
    obs_of = observation_map(alias, aliased_cell)
    if potential is not None:
        for s in range(N_STATES):
            if s == GOAL_STATE or cell(s)[1] == PUDDLE_ROW:
                continue
            obs, info = np.int64(obs_of[s]), {"state": cell(s)}
            if potential.kind == "state":
                phi_s[s] = potential(obs, info)
            else:
                phi_sa[s] = [potential(obs, info, a) for a in range(N_ACTIONS)]
    phi_s.flags.writeable = False
    phi_sa.flags.writeable = False
    return phi_s, phi_sa


@functools.cache
def paper_potential_tables() -> tuple[np.ndarray, np.ndarray]:
    """The paper's gridworld potentials with their defaults: (phi_PBRS[s], phi_PBA[s, a])."""
    phi_s, _ = potential_tables(potentials.for_scheme("pbrs", "puddle_jump"), alias=True)
    _, phi_sa = potential_tables(potentials.for_scheme("back", "puddle_jump"), alias=True)
    return phi_s, phi_sa
