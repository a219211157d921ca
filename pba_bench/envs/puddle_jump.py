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
from dataclasses import dataclass, field

import gymnasium as gym
import numba
import numpy as np

from pba_bench import exact, metrics, potentials
from pba_bench.config import Plain, require
from pba_bench.envs import tabular
from pba_bench.envs.spec import EnvSpec, GridLayout

PUDDLE_MODES = ("block", "restart")
ALIASED_CELLS = ([8, 9], [9, 8])



@dataclass
class PuddleJumpConfig:
    """``env=puddle_jump``: the paper's gridworld (conf/env/puddle_jump.yaml)."""

    name: str = "puddle_jump"
    p_jump: float = 0.2
    alias: bool = True
    max_episode_steps: int = 500
    default_episodes: int = 300
    converge_window: int = 10  # trailing window of the convergence test
    converge_fraction: float = 0.95  # ... whose mean env_return must stay >= fraction * J*
    puddle: str = "block"  # block (stay in place) | restart (back to the start: the authors' code)
    aliased_cell: list[int] = field(default_factory=lambda: [8, 9])  # the true cell observed as its mirror
    goal_reward: float = 999.95  # the reward of the step reaching the goal (-0.05 + 1000; the authors': 1000)
    state_potential: str | None = "pba_bench.paper_potentials:puddle_jump_pbrs"  # the env's built-in potentials
    action_potential: str | None = "pba_bench.paper_potentials:puddle_jump_pba"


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


def exact_model(p_jump: float, alias: bool = True, layout: Layout | None = None) -> tabular.ExactModel:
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
    return tabular.ExactModel(P, R, layout.obs_of_state(), START_STATE, (GOAL_STATE,))


class PuddleJumpEnv(gym.Env):
    """Gymnasium env ``pba_bench/PuddleJump-v0``: observation ``Discrete(100)``, actions ``Discrete(5)``.

    ``info["state"]`` holds the true (x, y); ``reset(options={"state": (x, y)})`` starts elsewhere
    (any cell but the goal and the puddle). Time limits come from gymnasium's ``TimeLimit``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, p_jump: float = 0.2, alias: bool = True, puddle: str = "block",
                 aliased_cell: tuple[int, int] = ALIASED_CELL, goal_reward: float = GOAL_STEP_REWARD,
                 render_mode: str | None = None):
        if not 0.0 <= p_jump <= 1.0:
            raise ValueError(f"p_jump={p_jump} must lie in [0, 1]")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r} must be None or 'rgb_array'")
        self.render_mode = render_mode
        self.p_jump = float(p_jump)
        self.layout = Layout(bool(alias), puddle, tuple(aliased_cell), float(goal_reward))
        self.alias = self.layout.alias
        self.observation_space = gym.spaces.Discrete(N_STATES)
        self.action_space = gym.spaces.Discrete(N_ACTIONS)
        self._obs_of_state = self.layout.obs_of_state()
        self._target, self._random_jump = self.layout.tables()
        self._state = START_STATE

    def model(self) -> tabular.ExactModel:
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

    def render(self) -> np.ndarray | None:
        """``rgb_array``: the grid (``picture``) with the agent's true cell (a dark square)."""
        if self.render_mode != "rgb_array":
            return None
        return picture(self.layout, agent=cell(self._state))

    def step(self, action):
        next_state, reward, terminated = transition.py_func(self._state, int(action), self.np_random, self.p_jump,
                                                            self._target, self._random_jump, self.layout.goal_reward)
        self._state = int(next_state)
        obs, info = self._observe()
        return obs, float(reward), bool(terminated), False, info


CELL_PX = 40  # a cell's side in rendered frames
COLOURS = {"floor": (245, 245, 240), "puddle": (110, 160, 220), "start": (200, 200, 200), "goal": (120, 200, 120),
           "aliased": (240, 170, 80), "agent": (40, 40, 40), "line": (180, 180, 180)}


def grid(env_cfg) -> GridLayout:
    """The gridworld as a ``GridLayout``: y up, the puddle row (no state: the agent never stands
    in it), start, goal, and the two cells that share an observation when ``alias`` (each shows
    the observation the agent sees there)."""
    layout = _layout(env_cfg)
    obs = layout.obs_of_state()
    cells = np.array([[obs[state_index(x, y)] if y != PUDDLE_ROW else -1 for x in range(SIZE)] for y in range(SIZE)])
    marks = {"puddle": tuple((x, PUDDLE_ROW) for x in range(SIZE)), "start": (START,), "goal": (GOAL,),
             "aliased": (layout.aliased_cell, layout.observed_twin) if layout.alias else ()}
    moves = ((0, 1), (0, -1), (-1, 0), (1, 0), None)  # up down left right; jump: a letter
    return GridLayout(cells, marks, moves, ACTION_NAMES)


def picture(layout: Layout, agent: tuple[int, int] | None = None) -> np.ndarray:
    """An (H, W, 3) uint8 frame of the grid, y up: floor, the puddle row, start, goal, the aliased
    pair (outlined when ``alias``), and the agent's cell as a dark inner square."""
    px = CELL_PX
    frame = np.empty((SIZE * px, SIZE * px, 3), np.uint8)
    frame[:] = COLOURS["floor"]

    def box(x, y, colour, inset=0):
        top = (SIZE - 1 - y) * px  # row 0 of the image is the top: y = SIZE - 1
        frame[top + inset:top + px - inset, x * px + inset:(x + 1) * px - inset] = colour

    for x in range(SIZE):
        box(x, PUDDLE_ROW, COLOURS["puddle"])
    box(*START, COLOURS["start"])
    box(*GOAL, COLOURS["goal"])
    if layout.alias:
        for c in (layout.aliased_cell, layout.observed_twin):
            box(*c, COLOURS["aliased"])
            box(*c, COLOURS["floor"], inset=4)
    frame[::px, :] = COLOURS["line"]
    frame[:, ::px] = COLOURS["line"]
    if agent is not None:
        box(*agent, COLOURS["agent"], inset=px // 4)
    return frame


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


@functools.lru_cache(maxsize=64)
def outcome_model(p_jump: float, layout: Layout = Layout()) -> tabular.OutcomeModel:
    """The grid as outcome tables (``pba_bench.envs.tabular``), replaying ``transition`` draw for draw.

    A jump from row 1 or 3 has two outcomes, success and staying; it succeeds when the draw is
    below ``p_jump`` (so ``cum`` = [p_jump, inf]); every other move has one and draws nothing.
    The start is fixed.
    """
    target, random_jump = layout.tables()
    outcomes = []
    for s in range(N_STATES):
        row = []
        for a in range(N_ACTIONS):
            moves = [(p_jump, int(target[s, a])), (1.0 - p_jump, s)] if random_jump[s, a] else [(1.0, int(target[s, a]))]
            row.append([(p, s2, layout.goal_reward if s2 == GOAL_STATE else STEP_REWARD, s2 == GOAL_STATE)
                        for p, s2 in moves])
        outcomes.append(row)
    cum = np.full((N_STATES, N_ACTIONS, 2), np.inf)
    cum[:, :, 0] = np.where(random_jump, p_jump, np.inf)
    start_probs = np.zeros(N_STATES)
    start_probs[START_STATE] = 1.0
    return tabular.from_outcomes(outcomes, start_probs, draws=random_jump.copy(), cum=cum, draw_start=False,
                                 obs_of=layout.obs_of_state())


def _layout(env_cfg) -> Layout:
    return Layout.of(env_cfg)


def make(env_cfg, render_mode: str | None = None) -> gym.Env:
    """``gymnasium.make("pba_bench/PuddleJump-v0")`` with the config's options and time limit."""
    return gym.make("pba_bench/PuddleJump-v0", p_jump=env_cfg.p_jump, max_episode_steps=env_cfg.max_episode_steps,
                    render_mode=render_mode, **_layout(env_cfg).env_kwargs())


def optimal_return(env_cfg) -> float | None:
    """J* of the fully observed env (the benchmark a converged policy must approach), time limit ignored."""
    return _optimal_return(float(env_cfg.p_jump), _layout(env_cfg))


@functools.lru_cache(maxsize=256)  # a sweep's runs share a handful of env configs
def _optimal_return(p_jump: float, layout: Layout) -> float | None:
    model = exact_model(p_jump, False, layout)
    return exact.optimal_return(model.P, model.R, model.start, model.terminal)


def convergence(env_cfg, curve: dict) -> dict:
    """The paper's gridworld rule: the trailing ``converge_window`` mean return stays >= converge_fraction * J*."""
    j_star = optimal_return(env_cfg)
    if j_star is None:
        return {"converged": False, "episodes_to_converge": None, "j_star": None, "converge_threshold": None}
    threshold = env_cfg.converge_fraction * j_star
    n = metrics.episodes_to_converge_by_return(curve["env_return"], env_cfg.converge_window, threshold)
    return {"converged": n is not None, "episodes_to_converge": n, "j_star": j_star, "converge_threshold": threshold}


def validate(cfg: Plain) -> None:
    """``ConfigError`` for the gridworld's keys."""
    e = cfg.env
    require(0.0 <= e.p_jump <= 1.0, "env.p_jump", e.p_jump, "a probability in [0, 1]")
    require(e.max_episode_steps >= 1, "env.max_episode_steps", e.max_episode_steps, "an integer >= 1")
    require(e.converge_window >= 1, "env.converge_window", e.converge_window, "an integer >= 1")
    require(e.p_jump > 0 or cfg.task != "exact", "env.p_jump", e.p_jump,
            "> 0 for experiment=exact (at p_jump = 0 the goal is unreachable and no policy has a value)")
    require(0.0 < e.converge_fraction <= 1.0, "env.converge_fraction", e.converge_fraction, "a fraction in (0, 1]")
    require(e.puddle in PUDDLE_MODES, "env.puddle", e.puddle, f"one of {list(PUDDLE_MODES)}")
    cell_ = list(e.aliased_cell)
    require(cell_ in ALIASED_CELLS, "env.aliased_cell", cell_, f"one of {list(ALIASED_CELLS)} "
            "(the true cell observed as the other)")
    require(isinstance(e.goal_reward, (int, float)) and np.isfinite(e.goal_reward), "env.goal_reward",
            e.goal_reward, "a finite number")


def tabulate(potential, env_cfg) -> tuple[np.ndarray, np.ndarray]:
    """The potential's tables over true states (``potential_tables``)."""
    layout = _layout(env_cfg)
    return potential_tables(potential, layout.alias, layout.aliased_cell)


def exact_analysis(env_cfg) -> dict:
    """J*, the best memoryless policy at the aliased observation, its episode length, PBRS check.

    The model follows the env's options (alias, aliased cell, puddle, goal reward); the PBRS check
    uses the paper's potential (it holds for any state potential with phi(goal) = 0).
    """
    layout = _layout(env_cfg)
    model = exact_model(env_cfg.p_jump, env_cfg.alias, layout)
    best = exact.best_memoryless_policy(model)
    twin = layout.observed_twin
    aliased_obs = state_index(*twin)
    phi_s, _ = paper_potential_tables()
    shaped = exact.evaluate(model, best.pi, 1.0, reward=exact.pbrs_reward(model, phi_s, 1.0))
    visits = best.evaluation.visits
    return {
        "p_jump": env_cfg.p_jump,
        "alias": env_cfg.alias,
        "j_star_mdp": best.j_star_mdp,
        "j_best_memoryless": best.evaluation.J,
        "certified_optimal": bool(best.j_star_mdp - best.evaluation.J < 1e-9),
        "policy_at_aliased_observation": dict(zip(ACTION_NAMES, best.pi[aliased_obs].tolist())),
        "deterministic": bool(np.isin(best.pi, (0.0, 1.0)).all()),
        "expected_episode_length": best.evaluation.expected_length,
        # the observed twin first: one_line names the aliased observation by it (committed
        # summaries have no key of their own for it)
        "expected_visits": {f"{twin}": float(visits[state_index(*twin)]),
                            f"{layout.aliased_cell}": float(visits[state_index(*layout.aliased_cell)])},
        "j_pbrs_shaped": shaped.J,
        "j_pbrs_shaped_plus_phi_s0": shaped.J + float(phi_s[model.start]),
    }


SPEC = EnvSpec(name="puddle_jump", schema=PuddleJumpConfig, make=make, convergence=convergence, validate=validate,
               tabular_model=lambda env_cfg: outcome_model(float(env_cfg.p_jump), _layout(env_cfg)),
               tabulate=tabulate, probe=tabulate, exact_analysis=exact_analysis, first_advice_action=UP, grid=grid)
