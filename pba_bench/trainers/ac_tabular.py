"""Tabular advantage actor-critic with PBRS / PBA (the paper's Algorithm AC-PBA) on puddle-jump.

Softmax actor theta[obs, a] and table critic V[obs], both 0 at start. Per step:

1. execute a_t, observe r_t, s_{t+1};
2. ``ahead`` only: draw a_{t+1} ~ pi(.|o_{t+1}) now (it enters delta_t; at a time-limit
   truncation it is drawn but never executed; at termination nothing is drawn);
3. delta_t and the actor target from ``shaping.shaped_td``;
4. theta[o_t, :] += lr_actor * target * grad log pi(a_t|o_t)   (pi evaluated at update time),
   V[o_t] += lr_critic * delta_t   (the box's minus sign for the critic is a typo: with it the
   critic would ascend its own TD error);
5. other schemes: draw a_{t+1} after the update, as in the paper's box.

Potentials are tabulated over true states (a potential may read the observation or the true cell
in ``info``); the actor and critic see only the observation. Options from the authors' notebook:
``algo.actor_update=taken_action`` updates only theta[o_t, a_t] += lr_actor*target*(1 - pi(a_t|o_t));
``scheme.lookback_start=start_up`` takes phi(s_-1, a_-1) = phi(start, up) at an episode's first step
(default 0); ``scheme.terminal_potential`` is phi(goal) for PBRS (default 0).

Two implementations consume the same numpy Generator in the same order and use the same
``math.exp``: ``train`` (compiled with numba, the one the CLI runs) and ``train_reference`` (a
plain Python loop over the gymnasium env, the oracle). A test proves their curves identical.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numba
import numpy as np

from pba_bench import potentials, shaping
from pba_bench.config import ACTOR_UPDATES, AcTabularConfig, PuddleJumpConfig
from pba_bench.envs import puddle_jump as pj
from pba_bench.trainers.result import RunResult, zero_curve
from pba_bench.trainers.tabular_policy import boltzmann_row, sample_action

CHUNKS = 100  # progress granularity: the compiled loop returns to Python this often per run


SOFTMAX, TAKEN_ACTION = range(len(ACTOR_UPDATES))  # algo.actor_update, by code


@numba.njit(cache=True)
def actor_critic_update(theta, V, o, a, target, delta, lr_actor, lr_critic, probs, actor_update=SOFTMAX):
    """theta[o] += lr_actor*target*(onehot(a) - probs);  V[o] += lr_critic*delta.

    ``actor_update=TAKEN_ACTION``: only theta[o, a] += lr_actor*target*(1 - probs[a]) (the authors'
    notebook; the other actions' entries of the softmax gradient are dropped).
    ``probs`` must hold pi(.|o) under the current theta (boltzmann_row just before).
    """
    step = lr_actor * target
    if actor_update == TAKEN_ACTION:
        theta[o, a] += step * (1.0 - probs[a])
    else:
        for b in range(theta.shape[1]):
            grad = (1.0 if b == a else 0.0) - probs[b]
            theta[o, b] += step * grad
    V[o] += lr_critic * delta


@numba.njit(cache=True)
def _run_episodes(theta, V, rng, first, count, env_return, shaped_return, length, reached,
                  obs_of, p_jump, target, random_jump, goal_reward, max_steps, phi_s, phi_sa,
                  scheme, gamma, lr_actor, lr_critic, actor_update, phi_first, phi_terminal):
    probs = np.empty(theta.shape[1])
    for ep in range(first, first + count):
        s = pj.START_STATE
        o = obs_of[s]
        boltzmann_row(theta, o, 1.0, probs)
        a = sample_action(probs, rng.random())
        phi_prev = phi_first
        ret = 0.0
        shaped_ret = 0.0
        t = 0
        while True:
            s2, r, terminated = pj.transition(s, a, rng, p_jump, target, random_jump, goal_reward)
            t += 1
            truncated = (not terminated) and t >= max_steps
            o2 = obs_of[s2]
            a2 = 0
            if scheme == shaping.AHEAD and not terminated:
                boltzmann_row(theta, o2, 1.0, probs)
                a2 = sample_action(probs, rng.random())
            shaped, delta, tgt = shaping.shaped_td(
                scheme, r, gamma, terminated, phi_s[s], phi_s[s2], phi_sa[s, a], phi_sa[s2, a2],
                phi_prev, V[o], V[o2], phi_terminal)
            boltzmann_row(theta, o, 1.0, probs)
            actor_critic_update(theta, V, o, a, tgt, delta, lr_actor, lr_critic, probs, actor_update)
            ret += r
            shaped_ret += shaped
            if terminated or truncated:
                break
            if scheme != shaping.AHEAD:
                boltzmann_row(theta, o2, 1.0, probs)
                a2 = sample_action(probs, rng.random())
            phi_prev = phi_sa[s, a]
            s, o, a = s2, o2, a2
        env_return[ep] = ret
        shaped_return[ep] = shaped_ret
        length[ep] = t
        reached[ep] = terminated


def _options(env: PuddleJumpConfig, scheme: potentials.Scheme, algo: AcTabularConfig) -> dict:
    """The arrays and codes both loops take, from the configs (one place, so they cannot differ)."""
    layout = pj.Layout.of(env)
    target, random_jump = layout.tables()
    phi_s, phi_sa = pj.potential_tables(scheme.potential, layout.alias, layout.aliased_cell)
    phi_first = float(phi_sa[pj.START_STATE, pj.UP]) if scheme.lookback_start == "start_up" else 0.0
    return dict(layout=layout, obs_of=layout.obs_of_state(), target=target, random_jump=random_jump,
                phi_s=phi_s, phi_sa=phi_sa, code=shaping.scheme_id(scheme.name),
                actor_update=ACTOR_UPDATES.index(algo.actor_update), phi_first=phi_first,
                phi_terminal=scheme.terminal_potential)


def train(env: PuddleJumpConfig, scheme: potentials.Scheme | str, algo: AcTabularConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None) -> RunResult:
    """Train tabular AC-PBA (compiled) for ``episodes`` episodes; ``on_progress(n)`` after each chunk.

    ``scheme``: a ``potentials.Scheme``, or a scheme name (then with the paper's potential).
    """
    scheme = potentials.as_scheme(scheme, env.name)
    opt = _options(env, scheme, algo)
    rng = np.random.default_rng(seed)
    theta = np.zeros((pj.N_STATES, pj.N_ACTIONS))
    V = np.zeros(pj.N_STATES)
    curve = zero_curve(episodes)
    chunk = max(1, -(-episodes // CHUNKS))
    for first in range(0, episodes, chunk):
        count = min(chunk, episodes - first)
        _run_episodes(theta, V, rng, first, count, curve["env_return"], curve["shaped_return"],
                      curve["length"], curve["reached_goal"], opt["obs_of"], env.p_jump, opt["target"],
                      opt["random_jump"], opt["layout"].goal_reward, env.max_episode_steps, opt["phi_s"],
                      opt["phi_sa"], opt["code"], algo.gamma, algo.lr_actor, algo.lr_critic, opt["actor_update"],
                      opt["phi_first"], opt["phi_terminal"])
        if on_progress is not None:
            on_progress(first + count)
    return RunResult(curve=curve, env_steps=int(curve["length"].sum()), params={"theta": theta, "V": V})


def train_reference(env: PuddleJumpConfig, scheme: potentials.Scheme | str, algo: AcTabularConfig, seed: int,
                    episodes: int, on_step: Callable[..., None] | None = None) -> RunResult:
    """The same algorithm as a plain Python loop over ``gymnasium.make("pba_bench/PuddleJump-v0")``.

    The correctness oracle for ``train``: same Generator (shared with the env), same draws in the
    same order, same arithmetic. ``on_step(step)`` gets a dict per step: obs, info, action, reward,
    next_obs, next_info, terminated, truncated and shaped_reward (r + F), to compare with wrappers.
    """
    scheme = potentials.as_scheme(scheme, env.name)
    opt = _options(env, scheme, algo)
    rng = np.random.default_rng(seed)
    gym_env = gym.make("pba_bench/PuddleJump-v0", p_jump=env.p_jump, max_episode_steps=env.max_episode_steps,
                       **opt["layout"].env_kwargs())
    gym_env.unwrapped.np_random = rng
    theta = np.zeros((pj.N_STATES, pj.N_ACTIONS))
    V = np.zeros(pj.N_STATES)
    probs = np.empty(pj.N_ACTIONS)
    phi_s, phi_sa, code = opt["phi_s"], opt["phi_sa"], opt["code"]
    gamma = algo.gamma
    boltzmann = boltzmann_row.py_func
    sample = sample_action.py_func
    update = actor_critic_update.py_func
    rule = shaping.shaped_td.py_func
    curve = zero_curve(episodes)
    for ep in range(episodes):
        o, info = gym_env.reset()
        s = pj.state_index(*info["state"])
        boltzmann(theta, o, 1.0, probs)
        a = sample(probs, rng.random())
        phi_prev, ret, shaped_ret, t = opt["phi_first"], 0.0, 0.0, 0
        while True:
            info_s = info
            o2, r, terminated, truncated, info = gym_env.step(a)
            s2 = pj.state_index(*info["state"])
            t += 1
            a2 = 0
            if code == shaping.AHEAD and not terminated:
                boltzmann(theta, o2, 1.0, probs)
                a2 = sample(probs, rng.random())
            shaped, delta, tgt = rule(code, r, gamma, terminated, phi_s[s], phi_s[s2], phi_sa[s, a],
                                      phi_sa[s2, a2], phi_prev, V[o], V[o2], opt["phi_terminal"])
            if on_step is not None:
                on_step(dict(obs=o, info=info_s, action=a, reward=r, next_obs=o2, next_info=info,
                             terminated=terminated, truncated=truncated, shaped_reward=shaped))
            boltzmann(theta, o, 1.0, probs)
            update(theta, V, o, a, tgt, delta, algo.lr_actor, algo.lr_critic, probs, opt["actor_update"])
            ret += r
            shaped_ret += shaped
            if terminated or truncated:
                break
            if code != shaping.AHEAD:
                boltzmann(theta, o2, 1.0, probs)
                a2 = sample(probs, rng.random())
            phi_prev = phi_sa[s, a]
            s, o, a = s2, o2, a2
        curve["env_return"][ep] = ret
        curve["shaped_return"][ep] = shaped_ret
        curve["length"][ep] = t
        curve["reached_goal"][ep] = terminated
    return RunResult(curve=curve, env_steps=int(curve["length"].sum()), params={"theta": theta, "V": V})
