"""Exact analysis on a known transition model (no sampling)."""

from __future__ import annotations

import numpy as np


def optimal_return(P: np.ndarray, R: np.ndarray, start: int, terminal: tuple[int, ...],
                   gamma: float = 1.0, tol: float = 1e-12, max_iter: int = 1_000_000) -> float | None:
    """J* of the fully observed MDP from ``start`` by value iteration; None if the goal is unreachable.

    With gamma = 1 this is a stochastic shortest-path problem: it is solved on the states that can
    reach a terminal state (others would diverge to -inf) and requires ``start`` among them.
    """
    n = P.shape[0]
    reach = np.zeros(n, dtype=bool)
    reach[list(terminal)] = True
    while True:  # backward reachability through any action with positive probability
        grown = reach | ((P[:, :, reach].sum(axis=2) > 0).any(axis=1))
        if (grown == reach).all():
            break
        reach = grown
    if not reach[start]:
        return None
    live = reach.copy()
    live[list(terminal)] = False
    V = np.zeros(n)
    for _ in range(max_iter):
        Q = R + gamma * P @ V
        # Actions that may leave the reachable set are never optimal for gamma = 1; mask them.
        Q = np.where(P[:, :, ~reach].sum(axis=2) > 0, -np.inf, Q)
        new = np.where(live, Q.max(axis=1), 0.0)
        if np.max(np.abs(new - V)) < tol:
            V = new
            break
        V = new
    return float(V[start])
