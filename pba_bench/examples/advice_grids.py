"""Behboudian et al.'s (2020) two tasks for advice from an arbitrary reward, with their advice rewards.

Both are deterministic grids (cells (row, column), row 1 at the top; actions 0 up, 1 right, 2 down,
3 left; a move into a wall stays put; reward only on reaching the goal, which terminates), observed
as ``(row - 1) * columns + (column - 1)``, and both give pba-bench their outcome model
(``outcome_model``), so the tabular learners run compiled:

- ``pba_bench/AdviceToy-v0``: 2x2, start bottom-left (2,1), goal top-right (1,2) with +1, an inner
  wall between the bottom-right (2,2) and the goal; 100-step limit. The only optimal first action is up.
- ``pba_bench/AdviceGrid-v0``: 20x20, start (1,1), goal (20,20) with +100; 10,000-step limit.

Advice rewards R'(obs, action, next_obs) (``scheme.advice_reward``): ``toy_good`` (1 on (1,1)->(1,2),
(2,1)->(1,1), (2,2)->(2,1)) and ``toy_bad`` (1 on (1,1)->(2,1), (2,1)->(2,2), (2,2)->(2,1)), as in
the authors' code; ``grid_good`` (1 for right or down, theirs) and ``grid_bad`` (1 for up or left:
ours, the mirror image, since their gridworld has no bad advice).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from pba_bench.envs import tabular

MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))  # up, right, down, left


class AdviceGridEnv(gym.Env):
    """A deterministic ``rows`` x ``columns`` grid; ``walls``: blocked moves ((from cell), (to cell)),
    both directions listed."""

    metadata = {"render_modes": []}

    def __init__(self, rows: int = 2, columns: int = 2, start=(2, 1), goal=(1, 2), goal_reward: float = 1.0,
                 walls=(((2, 2), (1, 2)), ((1, 2), (2, 2)))):
        self.rows, self.columns = int(rows), int(columns)
        self.start_cell, self.goal_cell = tuple(start), tuple(goal)
        self.goal_reward = float(goal_reward)
        self.walls = {(tuple(a), tuple(b)) for a, b in walls}
        self.observation_space = gym.spaces.Discrete(self.rows * self.columns)
        self.action_space = gym.spaces.Discrete(4)
        self.cell = self.start_cell

    def index(self, cell) -> int:
        """The observation of a cell."""
        return (cell[0] - 1) * self.columns + (cell[1] - 1)

    def move(self, cell, action: int):
        """(next cell, reward, terminated) of ``action`` in ``cell``."""
        dr, dc = MOVES[int(action)]
        nxt = (cell[0] + dr, cell[1] + dc)
        if not (1 <= nxt[0] <= self.rows and 1 <= nxt[1] <= self.columns) or (cell, nxt) in self.walls:
            nxt = cell
        done = nxt == self.goal_cell
        return nxt, (self.goal_reward if done else 0.0), done

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.cell = self.start_cell
        return self.index(self.cell), {}

    def step(self, action):
        self.cell, reward, done = self.move(self.cell, action)
        return self.index(self.cell), reward, done, False, {}

    def outcome_model(self) -> tabular.OutcomeModel:
        """The env as pba-bench's outcome tables (no random draws: every move is deterministic)."""
        cells = [(r, c) for r in range(1, self.rows + 1) for c in range(1, self.columns + 1)]
        outcomes = []
        for cell in cells:
            row = []
            for a in range(4):
                nxt, reward, done = self.move(cell, a) if cell != self.goal_cell else (cell, 0.0, True)
                row.append([(1.0, self.index(nxt), reward, done)])
            outcomes.append(row)
        start = np.zeros(len(cells))
        start[self.index(self.start_cell)] = 1.0
        return tabular.from_outcomes(outcomes, start, draws=np.zeros((len(cells), 4), np.bool_), draw_start=False)


def grid_20x20() -> AdviceGridEnv:
    """The 20x20 gridworld: start (1,1), goal (20,20) with +100, no inner walls."""
    return AdviceGridEnv(rows=20, columns=20, start=(1, 1), goal=(20, 20), goal_reward=100.0, walls=())


def _cell(obs: int, columns: int) -> tuple[int, int]:
    return int(obs) // columns + 1, int(obs) % columns + 1


TOY_GOOD = {((1, 1), (1, 2)), ((2, 1), (1, 1)), ((2, 2), (2, 1))}
TOY_BAD = {((1, 1), (2, 1)), ((2, 1), (2, 2)), ((2, 2), (2, 1))}


def toy_good(obs, action, next_obs) -> float:
    """Good advice on the 2x2 toy: 1 on (1,1)->(1,2), (2,1)->(1,1), (2,2)->(2,1), else 0."""
    return float((_cell(obs, 2), _cell(next_obs, 2)) in TOY_GOOD)


def toy_bad(obs, action, next_obs) -> float:
    """Bad advice on the 2x2 toy: 1 on (1,1)->(2,1), (2,1)->(2,2), (2,2)->(2,1), else 0."""
    return float((_cell(obs, 2), _cell(next_obs, 2)) in TOY_BAD)


def grid_good(obs, action, next_obs) -> float:
    """Good advice on the 20x20 grid: 1 for right (1) or down (2), else 0 (the authors')."""
    return float(int(action) in (1, 2))


def grid_bad(obs, action, next_obs) -> float:
    """Bad advice on the 20x20 grid: 1 for up (0) or left (3), else 0 (ours: the mirror of the good)."""
    return float(int(action) in (0, 3))


def toy_good_potential(obs, action, info) -> float:
    """The good advice as an action potential phi(s, a) (the toy is deterministic, so (s, a) fixes s'):
    for look-ahead / look-back advice on the toy, and the look-back fixed-point check (docs/theory.md)."""
    env = AdviceGridEnv()
    cell = _cell(obs, 2)
    return float((cell, env.move(cell, action)[0]) in TOY_GOOD)


TOY_STEPS_TO_GOAL = {0: 1, 1: 0, 2: 2, 3: 3}  # by observation: (1,1), the goal, the start (2,1), (2,2)


def toy_closer(obs, info) -> float:
    """A state potential on the toy: minus the fewest steps to the goal (0 at the goal)."""
    return -float(TOY_STEPS_TO_GOAL[int(obs)])


def grid_closer(obs, info) -> float:
    """A state potential on the 20x20 grid: minus the L1 distance to the goal over its largest (38)."""
    row, column = _cell(obs, 20)
    return -((20 - row) + (20 - column)) / 38.0


def grid_toward_goal(obs, action, info) -> float:
    """An action potential on the 20x20 grid: 1 for right or down (the good advice as phi(s, a))."""
    return float(int(action) in (1, 2))
