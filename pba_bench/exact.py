"""Exact analysis on a known model (``P[s,a,s']``, ``R[s,a]``, observation of each state): no sampling.

Policies are memoryless tables on observations, ``pi[obs, a]``; a state acts with its observation's
row. Episodic tasks: terminal states have value 0 and are excluded from the linear solves.
Every function takes the model's arrays, so it serves any finite env that exposes them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pba_bench import schemes
from pba_bench.errors import SingularPolicyError


@dataclass(frozen=True)
class Evaluation:
    """Exact values of one policy: V[s], Q[s,a], J = V(s0), occupancy d[s], expected episode length.

    ``visits`` is the discounted occupancy sum_t gamma^t P(s_t = s), the expected visits for gamma = 1.
    """

    V: np.ndarray
    Q: np.ndarray
    J: float
    visits: np.ndarray
    expected_length: float


def softmax(theta: np.ndarray) -> np.ndarray:
    """Row-wise softmax of a parameter table."""
    z = np.exp(theta - theta.max(axis=1, keepdims=True))
    return z / z.sum(axis=1, keepdims=True)


def _reachable(P_pi: np.ndarray, start: int) -> np.ndarray:
    reach = np.zeros(P_pi.shape[0], dtype=bool)
    reach[start] = True
    while True:
        grown = reach | (P_pi[reach] > 0).any(axis=0)
        if (grown == reach).all():
            return reach
        reach = grown


def expected_next(P: np.ndarray, V: np.ndarray) -> np.ndarray:
    """E[V(s') | s, a] that ignores V where P is 0 (V is nan on states a policy never reaches)."""
    with np.errstate(invalid="ignore"):
        return np.where(P > 0, P * V, 0.0).sum(axis=2)


def _live(model) -> np.ndarray:
    live = np.ones(model.P.shape[0], dtype=bool)
    live[list(model.terminal)] = False
    return live


def evaluate(model, pi_obs: np.ndarray, gamma: float = 1.0, reward: np.ndarray | None = None) -> Evaluation:
    """Evaluate the memoryless policy ``pi_obs`` by a linear solve (infinite horizon, no cap).

    The solve runs over the states the policy reaches from the start; V and Q are nan where they
    would need a state it never reaches (never for a policy with full support). ``reward`` replaces ``model.R`` (e.g. a shaped reward). Raises ``SingularPolicyError`` when
    I - gamma*P_pi is singular on the non-terminal states (with gamma = 1: a state from which the
    policy never terminates, e.g. any policy at p_jump = 0).
    """
    R = model.R if reward is None else reward
    pi_s = pi_obs[model.obs_of_state]
    P_all = np.einsum("sa,sat->st", pi_s, model.P)
    live = _reachable(P_all, model.start) & _live(model)
    P_pi = P_all[np.ix_(live, live)]
    r_pi = (pi_s * R).sum(axis=1)[live]
    A = np.eye(live.sum()) - gamma * P_pi
    if np.linalg.cond(A) > 1e12:
        raise SingularPolicyError(
            "policy evaluation is singular: under this policy some reachable state never reaches the "
            "goal (with gamma = 1 this happens whenever the goal is unreachable, e.g. p_jump = 0)")
    V = np.full(model.P.shape[0], np.nan)
    V[list(model.terminal)] = 0.0
    V[live] = np.linalg.solve(A, r_pi)
    Q = R + gamma * expected_next(model.P, V)  # nan only where an action may reach an unreached state
    Q[list(model.terminal)] = 0.0
    rho = np.zeros(live.sum())
    rho[int(live[:model.start].sum())] = 1.0
    visits = np.zeros(model.P.shape[0])
    visits[live] = np.linalg.solve(A.T, rho)  # sum_t gamma^t P(s_t = s): expected visits at gamma = 1
    steps = np.eye(live.sum()) - P_pi
    length = float(np.linalg.solve(steps, np.ones(live.sum())) @ rho) if np.linalg.cond(steps) < 1e12 else np.inf
    return Evaluation(V=V, Q=Q, J=float(V[model.start]), visits=visits, expected_length=length)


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
    leaves = P[:, :, ~reach].sum(axis=2) > 0  # such actions are never optimal for gamma = 1
    V = np.zeros(n)
    for _ in range(max_iter):
        Q = np.where(leaves, -np.inf, R + gamma * P @ V)
        new = np.where(live, Q.max(axis=1), 0.0)
        done = np.max(np.abs(new - V)) < tol
        V = new
        if done:
            break
    return float(V[start])


def optimal_q(model, gamma: float, tol: float = 1e-13, max_iter: int = 1_000_000) -> np.ndarray:
    """Q*[s, a] of the fully observed MDP by value iteration (gamma < 1; terminal states 0)."""
    if not 0.0 < gamma < 1.0:
        raise ValueError(f"optimal_q needs 0 < gamma < 1, got {gamma}")
    live = _live(model)
    V = np.zeros(model.P.shape[0])
    for _ in range(max_iter):
        Q = model.R + gamma * model.P @ V
        new = np.where(live, Q.max(axis=1), 0.0)
        if np.max(np.abs(new - V)) < tol:
            break
        V = new
    return model.R + gamma * model.P @ V


def optimal_return_within(P: np.ndarray, R: np.ndarray, start: int, terminal: tuple[int, ...], horizon: int,
                          gamma: float = 1.0) -> float:
    """J* when an episode is cut after ``horizon`` steps: backward induction over the steps left
    (the optimal policy may depend on them). What a time-limited agent can reach at best; with
    gamma = 1 it approaches ``optimal_return`` from below as the horizon grows."""
    live = np.ones(P.shape[0], dtype=bool)
    live[list(terminal)] = False
    V = np.zeros(P.shape[0])
    for _ in range(int(horizon)):
        V = np.where(live, (R + gamma * P @ V).max(axis=1), 0.0)
    return float(V[start])


@dataclass(frozen=True)
class MemorylessOptimum:
    """Result of ``best_memoryless_policy``: the policy, its exact value, and the MDP bound J*."""

    pi: np.ndarray
    evaluation: Evaluation
    j_star_mdp: float
    iterations: int


def best_memoryless_policy(model, gamma: float = 1.0, step: float = 1.0, iterations: int = 5000,
                           tol: float = 1e-9) -> MemorylessOptimum:
    """Best memoryless policy on observations by exact natural-gradient ascent (soft policy iteration).

    Each iteration evaluates pi exactly and sets theta[o] += step * A_o / max|A_o|, where A_o is the
    visit-weighted mean advantage over the states observed as o: the natural policy gradient of
    a softmax table under aliasing. Starts from the uniform policy. It stops when J is within
    ``tol`` of the fully observed optimum J* (an upper bound for any memoryless policy, so then the
    policy is certified optimal) or after ``iterations``. Each iteration first tries the greedy
    rounding of the current policy: if that deterministic policy attains J*, it is returned.
    """
    n_obs = int(model.obs_of_state.max()) + 1
    n_actions = model.P.shape[1]
    theta = np.zeros((n_obs, n_actions))
    j_star = optimal_return(model.P, model.R, model.start, model.terminal, gamma)
    if j_star is None:
        raise SingularPolicyError("the goal is unreachable from the start: no policy has a finite value")
    for it in range(1, iterations + 1):
        # Certificate: the greedy rounding of the current policy, evaluated exactly, attains the bound.
        greedy = np.eye(n_actions)[theta.argmax(axis=1)]
        try:
            rounded = evaluate(model, greedy, gamma)
            if j_star - rounded.J < tol:
                return MemorylessOptimum(pi=greedy, evaluation=rounded, j_star_mdp=j_star, iterations=it)
        except SingularPolicyError:
            pass  # the rounding traps the agent somewhere: keep ascending
        ev = evaluate(model, softmax(theta), gamma)
        if j_star - ev.J < tol:
            break
        adv = np.where(ev.visits[:, None] > 0, ev.Q - ev.V[:, None], 0.0)
        weighted = np.zeros((n_obs, n_actions))
        np.add.at(weighted, model.obs_of_state, ev.visits[:, None] * adv)
        mass = np.bincount(model.obs_of_state, weights=ev.visits, minlength=n_obs)
        direction = np.divide(weighted, mass[:, None], out=np.zeros_like(weighted), where=mass[:, None] > 0)
        scale = np.abs(direction).max()
        if scale == 0:
            break
        theta += step * direction / scale
    return MemorylessOptimum(pi=softmax(theta), evaluation=ev, j_star_mdp=j_star, iterations=it)


def pbrs_reward(model, phi_s: np.ndarray, gamma: float) -> np.ndarray:
    """Expected PBRS-shaped reward R + gamma*E[phi(s')] - phi(s), with phi(terminal) taken as 0."""
    phi = phi_s.copy()
    phi[list(model.terminal)] = 0.0
    return model.R + gamma * model.P @ phi - phi[:, None]


def lookahead_reward(model, pi_obs: np.ndarray, phi_sa: np.ndarray, gamma: float) -> np.ndarray:
    """Expected look-ahead-PBA reward R + gamma*E[phi(s',a')] - phi(s,a) under pi (phi(terminal,.) = 0)."""
    phi = phi_sa.copy()
    phi[list(model.terminal)] = 0.0
    next_phi = (pi_obs[model.obs_of_state] * phi).sum(axis=1)
    return model.R + gamma * model.P @ next_phi - phi


def lookback_critic(model, pi_obs: np.ndarray, phi_sa: np.ndarray, gamma: float) -> tuple[np.ndarray, np.ndarray]:
    """The tabular TD(0) fixed point under look-back PBA, and f(s) = E[phi(s_-1, a_-1) | s_t = s].

    The look-back reward at t depends on the previous step, so the state-only critic converges to
    V(s) = E[r + phi(s,a) - f(s)/gamma + gamma V(s') | s], the expectation over the on-policy visit
    distribution (phi_-1 = 0 at an episode's first step).
    """
    ev = evaluate(model, pi_obs, 1.0)  # visits only; the policy must be proper
    live = _live(model)
    pi_s = pi_obs[model.obs_of_state]
    inflow = np.einsum("s,sa,sa,sat->t", ev.visits, pi_s, phi_sa, model.P)  # sum of phi_-1 into t
    f = np.divide(inflow, ev.visits, out=np.zeros_like(inflow), where=ev.visits > 0)
    reward = model.R + phi_sa - f[:, None] / gamma
    V = evaluate(model, pi_obs, gamma, reward=reward).V
    V[~live] = 0.0
    return V, f


@dataclass(frozen=True)
class LookbackFixedPoint:
    """SARSA's tabular fixed point under look-back advice and a fixed behaviour policy (docs/theory.md).

    ``Q``: the fixed point; ``Q_pi``: the unshaped action values of the policy; ``f[s]`` =
    E[phi(s_-1, a_-1) | s_t = s] over the on-policy visits (0 at a first step); ``guess``:
    Q_pi - f/gamma, what a trajectory's telescoping suggests; ``spread[s]``: max_a - min_a of
    Q - Q_pi in s (0 everywhere iff Q is Q_pi shifted by a function of s alone).
    """

    Q: np.ndarray
    Q_pi: np.ndarray
    f: np.ndarray
    guess: np.ndarray
    spread: np.ndarray


def lookback_q_fixed_point(model, pi_obs: np.ndarray, phi_sa: np.ndarray, gamma: float) -> LookbackFixedPoint:
    """The point where SARSA's expected update under look-back PBA vanishes for every pair the policy
    visits: Q(s,a) = R(s,a) + phi(s,a) - f(s)/gamma + gamma E[Q(s',a') | s,a], a' ~ pi.

    The reward at t, phi(s_t,a_t) - phi(s_-1,a_-1)/gamma, depends on the pair before (s_t, a_t); with a
    memoryless policy a_t depends on the past only through s_t, so the predecessor's expected
    potential given (s_t, a_t) is f(s_t) whatever a_t. The solve is on-policy with full support assumed
    (visits > 0 where compared); phi of terminal states is 0.
    """
    ev = evaluate(model, pi_obs, gamma)
    phi = phi_sa.copy()
    phi[list(model.terminal)] = 0.0
    _, f = lookback_critic(model, pi_obs, phi, gamma)
    Q = evaluate(model, pi_obs, gamma, reward=model.R + phi - f[:, None] / gamma).Q
    gap = Q - ev.Q
    return LookbackFixedPoint(Q=Q, Q_pi=ev.Q, f=f, guess=ev.Q - f[:, None] / gamma,
                              spread=gap.max(axis=1) - gap.min(axis=1))


def expected_actor_update(model, theta: np.ndarray, scheme: str, phi_s: np.ndarray, phi_sa: np.ndarray,
                          gamma: float, add_back: bool) -> np.ndarray:
    """E[target * grad log pi] per state, visit-weighted and summed: AC-PBA's mean actor step direction.

    The critic is exact for each scheme (V_M, V_M' for PBRS and look-ahead, the look-back TD fixed
    point). ``add_back`` adds phi(s,a) to look-ahead's target (Algorithm AC-PBA) and
    f(s)/gamma = E[phi(s_-1,a_-1)|s]/gamma to look-back's (the paper's eq. 4). Fully observed
    models only (the critic is a function of the state).
    """
    live = _live(model)
    if not np.array_equal(model.obs_of_state[live], np.flatnonzero(live)):
        raise ValueError("expected_actor_update needs a fully observed model (alias=false)")
    pi = softmax(theta)
    ev = evaluate(model, pi, gamma)
    phi = phi_sa.copy()
    phi[~live] = 0.0
    spec = schemes.spec(scheme)
    if spec.learned:
        raise ValueError(f"scheme={scheme}: a learned potential has no exact critic here")
    form = spec.td_form
    if form == "none":
        target = ev.Q - ev.V[:, None]
    elif form == "pbrs":
        crit = evaluate(model, pi, gamma, reward=pbrs_reward(model, phi_s, gamma))
        target = crit.Q - crit.V[:, None]
    elif form == "ahead":
        crit = evaluate(model, pi, gamma, reward=lookahead_reward(model, pi, phi_sa, gamma))
        target = crit.Q - crit.V[:, None] + (phi if add_back else 0.0)
    elif form == "back":
        V, f = lookback_critic(model, pi, phi, gamma)
        q = model.R + phi - f[:, None] / gamma + gamma * expected_next(model.P, V)
        target = q - V[:, None] + (f[:, None] / gamma if add_back else 0.0)
    else:
        raise ValueError(f"unknown scheme {scheme!r}")
    pi_s = pi[model.obs_of_state]
    mean_target = (pi_s * target).sum(axis=1, keepdims=True)
    per_state = ev.visits[:, None] * pi_s * (target - mean_target)  # sum_a pi (e_a - pi) target_a
    visited = live & (ev.visits > 0)
    update = np.zeros_like(theta)
    np.add.at(update, model.obs_of_state[visited], per_state[visited])
    return update


def finite_difference_gradient(model, theta: np.ndarray, gamma: float, eps: float = 1e-5) -> np.ndarray:
    """dJ_M/dtheta by central differences of the exact J (independent of any gradient formula)."""
    grad = np.zeros_like(theta)
    for idx in np.ndindex(theta.shape):
        plus, minus = theta.copy(), theta.copy()
        plus[idx] += eps
        minus[idx] -= eps
        grad[idx] = (evaluate(model, softmax(plus), gamma).J - evaluate(model, softmax(minus), gamma).J) / (2 * eps)
    return grad


def lookback_gap_terms(model, theta: np.ndarray, phi_sa: np.ndarray, eps: float = 1e-5) -> tuple[np.ndarray, np.ndarray]:
    """The two parts of look-back's gap to the true gradient (gamma = 1), by central differences.

    Returns (sum_s d(s) grad f(s), grad E[phi(s_T-1, a_T-1)]). The first is the state-only critic
    treating f(s) = E[phi(s_-1,a_-1)|s] as if it did not depend on the policy; the second is the
    potential of the last action before termination, which no later -phi/gamma cancels. Derived
    in docs/theory.md ("Look-back PBA and the true gradient") and pinned in tests/test_exact.py.
    """
    phi = phi_sa.copy()
    phi[list(model.terminal)] = 0.0
    into_terminal = model.P[:, :, list(model.terminal)].sum(axis=2)
    visits = evaluate(model, softmax(theta)).visits

    def f_of(th):
        return lookback_critic(model, softmax(th), phi, 1.0)[1]

    def last_phi(th):
        pi = softmax(th)
        return float(np.einsum("s,sa,sa,sa->", evaluate(model, pi).visits, pi[model.obs_of_state], phi, into_terminal))

    critic, last = np.zeros_like(theta), np.zeros_like(theta)
    for idx in np.ndindex(theta.shape):
        plus, minus = theta.copy(), theta.copy()
        plus[idx] += eps
        minus[idx] -= eps
        critic[idx] = visits @ (f_of(plus) - f_of(minus)) / (2 * eps)
        last[idx] = (last_phi(plus) - last_phi(minus)) / (2 * eps)
    return critic, last


def write_gap(folder, name: str, claim: str, gap: float, scale: float | None = None, **setup) -> dict:
    """Write ``<folder>/<name>.json``: one exact check's measured ``gap`` (the largest absolute
    difference the claim says is 0), the ``scale`` it is measured against (e.g. max |grad J|; its
    ``relative_gap``) and the ``setup`` that reproduces it; returns the summary."""
    import json
    from pathlib import Path

    summary = {"claim": claim, "gap": float(gap),
               **({} if scale is None else {"scale": float(scale), "relative_gap": float(gap) / float(scale)}),
               "setup": setup}
    path = Path(folder) / f"{name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(summary, indent=2) + "\n")
    return summary
