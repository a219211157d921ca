"""Tabular soft Q-learning with PBRS on puddle-jump observations (paper Sec. IV, eqs. 6-11).

V(o) = alpha * log sum_a exp(Q(o,a)/alpha); Boltzmann policy pi(a|o) = exp((Q(o,a) - V(o))/alpha);
update Q(o,a) += lr * (r + F + gamma*V(o') - Q(o,a)) with V(terminal) := 0 and F from
``shaping.shaped_td`` (``none`` or ``pbrs``). ``q_init=potential`` starts from Q0 + phi(s), the
agent Prop. 2 says learns exactly like the PBRS agent started from Q0.

Per step: draw a ~ pi(.|o) from the current table, execute it, update. Compiled with numba; it
shares the gridworld's ``transition`` and the tabular policy helpers with the actor-critic.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numba
import numpy as np

from pba_bench import potentials, shaping
from pba_bench.config import PuddleJumpConfig, SoftQConfig
from pba_bench.envs import puddle_jump as pj
from pba_bench.errors import ConfigError
from pba_bench.trainers.result import RunResult, zero_curve
from pba_bench.trainers.tabular_policy import boltzmann_row, sample_action

CHUNKS = 100


@numba.njit(cache=True)
def _run_episodes(Q, rng, first, count, env_return, shaped_return, length, reached, obs_of, p_jump,
                  target, random_jump, goal_reward, max_steps, phi_s, terminal_potential, scheme, gamma, alpha, lr,
                  trace_o, trace_a, trace_dq, trace_start):
    probs = np.empty(Q.shape[1])
    spare = np.empty(Q.shape[1])
    k = trace_start
    for ep in range(first, first + count):
        s = pj.START_STATE
        ret = 0.0
        shaped_ret = 0.0
        t = 0
        while True:
            o = obs_of[s]
            boltzmann_row(Q, o, alpha, probs)
            a = sample_action(probs, rng.random())
            s2, r, terminated = pj.transition(s, a, rng, p_jump, target, random_jump, goal_reward)
            t += 1
            # V(terminal) := 0 always; phi(terminal) is ``terminal_potential`` (0 by convention;
            # the Prop. 2 experiment sets it non-zero to show why the convention is needed).
            v_next = 0.0 if terminated else boltzmann_row(Q, obs_of[s2], alpha, spare)
            phi_next = terminal_potential if terminated else phi_s[s2]
            shaped, delta, _ = shaping.shaped_td(scheme, r, gamma, False, phi_s[s], phi_next,
                                                 0.0, 0.0, 0.0, Q[o, a], v_next)
            Q[o, a] += lr * delta
            if trace_o.size > 0:
                trace_o[k] = o
                trace_a[k] = a
                trace_dq[k] = lr * delta
                k += 1
            ret += r
            shaped_ret += shaped
            if terminated or t >= max_steps:
                break
            s = s2
        env_return[ep] = ret
        shaped_return[ep] = shaped_ret
        length[ep] = t
        reached[ep] = terminated
    return k


def _state_potential(scheme: potentials.Scheme) -> potentials.Potential:
    """The PBRS potential of ``scheme``; for ``none`` (q_init=potential), the paper's when it has none."""
    return scheme.potential or potentials.for_scheme("pbrs", "puddle_jump")


def observation_potential(env: PuddleJumpConfig, scheme: potentials.Scheme) -> np.ndarray:
    """phi_PBRS per observation, for Q0 + phi (aliased states must share their potential)."""
    layout = pj.Layout.of(env)
    phi_s, _ = pj.potential_tables(_state_potential(scheme), layout.alias, layout.aliased_cell)
    obs_of = layout.obs_of_state()
    phi_obs = np.zeros(pj.N_STATES)
    phi_obs[obs_of] = phi_s
    if not np.array_equal(phi_obs[obs_of], phi_s):
        raise ConfigError(f"scheme.potential={_state_potential(scheme).path} differs between the aliased states: "
                          "Q0 + phi(obs) (algo.q_init=potential) needs one value per observation")
    return phi_obs


def train(env: PuddleJumpConfig, scheme: potentials.Scheme | str, algo: SoftQConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, terminal_potential: float = 0.0,
          record: bool = False) -> RunResult:
    """Train tabular soft Q-learning. ``record`` keeps every update (obs, action, lr*delta) in ``params``.

    ``scheme``: ``pbrs`` shapes with its potential; ``none`` does not shape (its potential, if
    given, is the phi of algo.q_init=potential; else the paper's).
    """
    scheme = potentials.as_scheme(scheme, env.name)
    rng = np.random.default_rng(seed)
    layout = pj.Layout.of(env)
    target, random_jump = layout.tables()
    phi_s, _ = pj.potential_tables(scheme.potential if scheme.name == "pbrs" else None, layout.alias,
                                   layout.aliased_cell)
    Q = np.zeros((pj.N_STATES, pj.N_ACTIONS))
    if algo.q_init == "potential":
        Q += observation_potential(env, scheme)[:, None]
    size = episodes * env.max_episode_steps if record else 0
    trace_o, trace_a = np.zeros(size, np.int64), np.zeros(size, np.int64)
    trace_dq = np.zeros(size)
    curve = zero_curve(episodes)
    chunk = max(1, -(-episodes // CHUNKS))
    k = 0
    for first in range(0, episodes, chunk):
        count = min(chunk, episodes - first)
        k = _run_episodes(Q, rng, first, count, curve["env_return"], curve["shaped_return"], curve["length"],
                          curve["reached_goal"], layout.obs_of_state(), env.p_jump, target, random_jump,
                          layout.goal_reward, env.max_episode_steps,
                          phi_s, terminal_potential, shaping.scheme_id(scheme.name), algo.gamma, algo.alpha, algo.lr,
                          trace_o, trace_a, trace_dq, k)
        if on_progress is not None:
            on_progress(first + count)
    params = {"Q": Q}
    if record:
        params.update(trace_obs=trace_o[:k], trace_action=trace_a[:k], trace_dq=trace_dq[:k])
    return RunResult(curve=curve, env_steps=int(curve["length"].sum()), params=params)


def equivalence(env: PuddleJumpConfig, algo: SoftQConfig, seed: int, episodes: int,
                terminal_potential: float = 0.0, scheme: potentials.Scheme | str = "pbrs") -> dict:
    """Prop. 2 as an experiment: PBRS from Q0 vs no shaping from Q0 + phi, same seed (same stream).

    Returns the largest |Delta Q_k - Delta Q'_k| over every step k and entry (over the steps while
    both agents took the same actions), the largest |Q' - Q - phi| at the end, whether the action
    sequences agree, and the number of updates and terminal transitions compared.
    """
    pbrs = potentials.as_scheme(scheme, env.name)
    zero, init = replace(algo, q_init="zero"), replace(algo, q_init="potential")
    shaped = train(env, pbrs, zero, seed, episodes, terminal_potential=terminal_potential, record=True)
    unshaped = potentials.Scheme("none", pbrs.potential)  # its potential only initialises Q0 + phi
    plain = train(env, unshaped, init, seed, episodes, record=True)
    a, b = shaped.params, plain.params
    n = min(len(a["trace_obs"]), len(b["trace_obs"]))
    same = (a["trace_obs"][:n] == b["trace_obs"][:n]) & (a["trace_action"][:n] == b["trace_action"][:n])
    agree = bool(same.all()) and len(a["trace_obs"]) == len(b["trace_obs"])
    common = n if same.all() else int(np.argmin(same))
    entry = a["trace_obs"][:common] * pj.N_ACTIONS + a["trace_action"][:common]
    diff = a["trace_dq"][:common] - b["trace_dq"][:common]
    # Running per-entry sums of the update differences = (Delta Q_k - Delta Q'_k) at the entry touched.
    order = np.argsort(entry, kind="stable")
    sums = np.cumsum(diff[order])
    starts = np.r_[0, np.flatnonzero(np.diff(entry[order])) + 1]
    offsets = np.repeat(np.r_[0.0, sums[starts[1:] - 1]], np.diff(np.r_[starts, common]))
    max_gap = float(np.abs(sums - offsets).max()) if common else 0.0
    phi_obs = observation_potential(env, unshaped)
    scale = float(np.abs(b["Q"]).max())
    terminals = int(shaped.curve["reached_goal"].sum())
    return {
        "max_abs_delta_q_gap": max_gap,
        "max_abs_q_gap_final": float(np.abs(b["Q"] - a["Q"] - phi_obs[:, None]).max()),
        "relative_q_gap_final": float(np.abs(b["Q"] - a["Q"] - phi_obs[:, None]).max() / scale),
        "actions_agree": agree,
        "steps_compared": common,
        "first_disagreement": None if agree else common,
        "terminal_transitions": terminals,
        "terminal_potential": terminal_potential,
    }
