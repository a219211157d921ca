"""Finite envs as outcome tables, so that compiled loops replay gymnasium's own sampling bit for bit.

An ``OutcomeModel`` lists, for every (state, action), its K possible outcomes (next state, reward,
terminated) with the cumulative probabilities gymnasium's toy-text envs sample them by
(``categorical_sample``: the first outcome whose cumulative probability exceeds one
``np_random.random()`` draw, the first outcome if none does). ``draws[s, a]`` says whether that
step consumes a draw at all (toy-text: always; the gridworld: only a jump from rows 1 and 3), and
the start state is drawn the same way from ``start_cum`` if ``draw_start``.

``toy_text_model`` builds the model of gymnasium's ``FrozenLakeEnv``, ``CliffWalkingEnv`` and
``TaxiEnv`` (not with ``fickle_passenger``, whose extra draws are not in its tables); ``model_of``
also takes a model an env offers itself (``outcome_model()``); for any other finite env the
trainers run their plain loop over ``gymnasium.make``. ``exact_model`` turns a
model into the arrays ``pba_bench.exact`` takes. ``OutcomeModel.arrays`` is the one shape the
compiled loops take a model in (an ``Arrays`` namedtuple, which numba takes as it is), stepped by
``step_in`` and started by ``start_in``.
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass
from functools import cached_property

import numba
import numpy as np


# What a compiled loop reads of an ``OutcomeModel``: its tables and its start rule, in one namedtuple.
Arrays = namedtuple("Arrays", "obs_of next_state cum reward terminated n_outcomes draws start_cum draw_start start_state")


@dataclass(frozen=True)
class OutcomeModel:
    """Outcome tables of a finite env; states are indices 0..S-1, observed as ``obs_of[s]``."""

    next_state: np.ndarray  # (S, A, K) int64
    prob: np.ndarray  # (S, A, K) float64, 0 beyond n_outcomes
    cum: np.ndarray  # (S, A, K) float64: what a draw is compared with
    reward: np.ndarray  # (S, A, K) float64
    terminated: np.ndarray  # (S, A, K) bool
    n_outcomes: np.ndarray  # (S, A) int64
    draws: np.ndarray  # (S, A) bool: the step draws np_random.random() once
    start_cum: np.ndarray  # (S,) float64
    draw_start: bool
    start_state: int  # the start when not draw_start
    obs_of: np.ndarray  # (S,) int64

    @property
    def n_states(self) -> int:
        return self.next_state.shape[0]

    @property
    def n_actions(self) -> int:
        return self.next_state.shape[1]

    @property
    def n_obs(self) -> int:
        return int(self.obs_of.max()) + 1

    @cached_property
    def arrays(self) -> Arrays:
        """The model as the compiled loops take it (built once per model; the same arrays, not copies)."""
        return Arrays(self.obs_of, self.next_state, self.cum, self.reward, self.terminated, self.n_outcomes,
                      self.draws, self.start_cum, bool(self.draw_start), int(self.start_state))


@numba.njit(cache=True)
def categorical(cum, n, u):
    """gymnasium's ``categorical_sample``: the first k < n with cum[k] > u, else 0 (its argmax of all-False)."""
    for k in range(n):
        if cum[k] > u:
            return k
    return 0


@numba.njit(cache=True)
def outcome(s, a, rng, cum, n_outcomes, draws):
    """The index k of the outcome of action ``a`` in state ``s``, drawing from ``rng`` as the env does."""
    if draws[s, a]:
        return categorical(cum[s, a], n_outcomes[s, a], rng.random())
    return 0


@numba.njit(cache=True)
def step(s, a, rng, next_state, cum, reward, terminated, n_outcomes, draws):
    """(next state, reward, terminated) of action ``a`` in state ``s``, drawing from ``rng`` as the env does."""
    k = outcome(s, a, rng, cum, n_outcomes, draws)
    return next_state[s, a, k], reward[s, a, k], terminated[s, a, k]


@numba.njit(cache=True)
def start(rng, start_cum, draw_start, start_state):
    """An episode's first state, drawn as the env's ``reset`` draws it."""
    if draw_start:
        return categorical(start_cum, start_cum.shape[0], rng.random())
    return start_state


@numba.njit(cache=True)
def outcome_in(s, a, rng, M):
    """``outcome`` on an ``Arrays`` model ``M``: the index of the outcome of ``a`` in ``s``."""
    return outcome(s, a, rng, M.cum, M.n_outcomes, M.draws)


@numba.njit(cache=True)
def step_in(s, a, rng, M):
    """``step`` on an ``Arrays`` model ``M``: (next state, reward, terminated), drawing as the env does."""
    k = outcome(s, a, rng, M.cum, M.n_outcomes, M.draws)
    return M.next_state[s, a, k], M.reward[s, a, k], M.terminated[s, a, k]


@numba.njit(cache=True)
def start_in(rng, M):
    """``start`` on an ``Arrays`` model ``M``: an episode's first state."""
    return start(rng, M.start_cum, M.draw_start, M.start_state)


def from_outcomes(outcomes: list[list[list[tuple]]], start_probs: np.ndarray, *, draws: np.ndarray | None = None,
                  cum: np.ndarray | None = None, draw_start: bool = True, obs_of: np.ndarray | None = None
                  ) -> OutcomeModel:
    """A model from ``outcomes[s][a] = [(prob, next_state, reward, terminated), ...]`` (toy-text's ``P``).

    ``cum`` defaults to ``np.cumsum`` of each list's probabilities (what gymnasium compares with),
    ``draws`` to every step drawing, ``obs_of`` to the identity.
    """
    S, A = len(outcomes), len(outcomes[0])
    K = max(len(outcomes[s][a]) for s in range(S) for a in range(A))
    next_state = np.zeros((S, A, K), np.int64)
    prob, reward = np.zeros((S, A, K)), np.zeros((S, A, K))
    terminated = np.zeros((S, A, K), np.bool_)
    n_outcomes = np.zeros((S, A), np.int64)
    own_cum = np.full((S, A, K), np.inf)
    for s in range(S):
        for a in range(A):
            rows = outcomes[s][a]
            n_outcomes[s, a] = len(rows)
            own_cum[s, a, :len(rows)] = np.cumsum([r[0] for r in rows])
            for k, (p, s2, r, t) in enumerate(rows):
                prob[s, a, k], next_state[s, a, k], reward[s, a, k], terminated[s, a, k] = p, s2, r, t
    start_probs = np.asarray(start_probs, np.float64)
    return OutcomeModel(next_state, prob, own_cum if cum is None else cum, reward, terminated, n_outcomes,
                        np.ones((S, A), np.bool_) if draws is None else draws, np.cumsum(start_probs),
                        bool(draw_start), int(np.argmax(start_probs)),
                        np.arange(S, dtype=np.int64) if obs_of is None else obs_of)


def toy_text_model(env) -> OutcomeModel | None:
    """The model of a gymnasium toy-text env (FrozenLake, CliffWalking, Taxi), or None for any other env.

    Exact classes only: a subclass may step differently. Taxi with ``fickle_passenger`` draws
    outside its tables, so it is None too.
    """
    from gymnasium.envs.toy_text.cliffwalking import CliffWalkingEnv
    from gymnasium.envs.toy_text.frozen_lake import FrozenLakeEnv
    from gymnasium.envs.toy_text.taxi import TaxiEnv

    inner = env.unwrapped
    if type(inner) not in (FrozenLakeEnv, CliffWalkingEnv, TaxiEnv) or getattr(inner, "fickle_passenger", False):
        return None
    S, A = inner.observation_space.n, inner.action_space.n
    return from_outcomes([[inner.P[s][a] for a in range(A)] for s in range(S)], inner.initial_state_distrib)


def model_of(env) -> OutcomeModel | None:
    """The outcome model of a gymnasium env: its own, if its unwrapped env has an ``outcome_model()``
    method (a user's finite env may offer one: it must replay the env's ``np_random`` draws exactly),
    else a toy-text env's (``toy_text_model``), else None."""
    own = getattr(env.unwrapped, "outcome_model", None)
    return own() if callable(own) else toy_text_model(env)


@dataclass(frozen=True)
class ExactModel:
    """What ``pba_bench.exact`` takes: ``P[s, a, s']``, expected reward ``R[s, a]``, the observation
    of each state, the start state and the terminal states (absorbing in ``P``, zero reward)."""

    P: np.ndarray
    R: np.ndarray
    obs_of_state: np.ndarray
    start: int
    terminal: tuple[int, ...]

    @property
    def n_obs(self) -> int:
        return int(self.obs_of_state.max()) + 1


def exact_model(model: OutcomeModel) -> ExactModel:
    """The MDP of an outcome model: terminal states are those a terminating outcome leads to (value 0,
    absorbing, no reward). ``ValueError`` if the start is random (``pba_bench.exact`` takes one start)."""
    if model.draw_start and np.count_nonzero(np.diff(np.r_[0.0, model.start_cum])) > 1:
        raise ValueError("the env's start state is random; pba_bench.exact takes one start state")
    S, A = model.n_states, model.n_actions
    P, R = np.zeros((S, A, S)), np.zeros((S, A))
    for k in range(model.next_state.shape[2]):
        live = k < model.n_outcomes
        np.add.at(P, (*np.nonzero(live), model.next_state[live, k]), model.prob[live, k])
        R += np.where(live, model.prob[:, :, k] * model.reward[:, :, k], 0.0)
    terminal = tuple(int(s) for s in np.unique(model.next_state[model.terminated & (np.arange(
        model.next_state.shape[2]) < model.n_outcomes[:, :, None])]))
    for s in terminal:
        P[s], R[s] = 0.0, 0.0
        P[s, :, s] = 1.0
    return ExactModel(P, R, model.obs_of, model.start_state, terminal)


def potential_tables(potential, model: OutcomeModel, info_of=lambda s: {}) -> tuple[np.ndarray, np.ndarray]:
    """(phi_s[s], phi_sa[s, a]) of a potential over the model's states, called with
    (``obs_of[s]`` as an int, ``info_of(s)``[, a]); the table of the other kind is 0."""
    phi_s, phi_sa = np.zeros(model.n_states), np.zeros((model.n_states, model.n_actions))
    if potential is not None:
        for s in range(model.n_states):
            obs, info = int(model.obs_of[s]), info_of(s)
            if potential.kind == "state":
                phi_s[s] = potential(obs, info)
            else:
                phi_sa[s] = [potential(obs, info, a) for a in range(model.n_actions)]
    return phi_s, phi_sa
