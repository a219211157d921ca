"""Tabular advantage actor-critic with PBRS / PBA (the paper's Algorithm AC-PBA) on any finite env.

Softmax actor theta[obs, a] and table critic V[obs], both 0 at start. Per step:

1. execute a_t, observe r_t, s_{t+1};
2. ``ahead`` only: draw a_{t+1} ~ pi(.|o_{t+1}) now (it enters delta_t; at a time-limit
   truncation it is drawn but never executed; at termination nothing is drawn);
3. delta_t and the actor target from ``shaping.shaped_td``;
4. theta[o_t, :] += lr_actor * target * grad log pi(a_t|o_t)   (pi evaluated at update time),
   V[o_t] += lr_critic * delta_t   (the box's minus sign for the critic is a typo: with it the
   critic would ascend its own TD error);
5. other schemes: draw a_{t+1} after the update, as in the paper's box.

Compiled runs tabulate potentials over the env's true states (on the gridworld a potential may read
the observation or the true cell in ``info``); the actor and critic see only the observation.
Options from the authors' notebook:
``algo.actor_update=taken_action`` updates only theta[o_t, a_t] += lr_actor*target*(1 - pi(a_t|o_t));
``scheme.lookback_start=start_up`` takes phi(s_-1, a_-1) = phi(start, up) at an episode's first step
(default 0); ``scheme.terminal_potential`` is phi(goal) for PBRS (default 0).

Two implementations consume the same numpy Generator in the same order and use the same
``math.exp``: the compiled loop (numba, over the env's ``tabular_model``: the gridworld and
gymnasium's toy-text envs) and ``train_reference`` (a plain Python loop over the gymnasium env:
the oracle, and the trainer of every other finite env). Tests prove their curves identical.
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Callable

import numba
import numpy as np

from pba_bench import potentials, shaping
from pba_bench.envs import registry, tabular
from pba_bench.trainers import diagnostics, driver, evaluation as evaluation_
from pba_bench.trainers import run as run_
from pba_bench.trainers.ac_tabular import ACTOR_UPDATES, AcTabularConfig
from pba_bench.trainers.result import RunResult, set_row
from pba_bench.trainers.tabular_policy import boltzmann_row, sample_action

SOFTMAX, TAKEN_ACTION = range(len(ACTOR_UPDATES))  # algo.actor_update, by code
# What the compiled segment reads besides the tables and the model: the run's rule.
Rule = namedtuple("Rule", "scheme gamma lr_actor lr_critic actor_update first_action phi_terminal max_steps")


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
def segment(theta, V, rng, first, count, curve_env_return, curve_shaped_return, curve_length, curve_reached, M,
            phi_s, phi_sa, R, sums):
    """Episodes ``first .. first + count - 1`` of AC-PBA over the outcome model ``M`` (``tabular.Arrays``),
    updating theta and V in place and filling the curve's rows; ``R``: the run's ``Rule``."""
    probs = np.empty(theta.shape[1])
    for ep in range(first, first + count):
        s = tabular.start_in(rng, M)
        o = M.obs_of[s]
        boltzmann_row(theta, o, 1.0, probs)
        a = sample_action(probs, rng.random())
        phi_prev = phi_sa[s, R.first_action] if R.first_action >= 0 else 0.0
        ret = 0.0
        shaped_ret = 0.0
        t = 0
        while True:
            s2, r, terminated = tabular.step_in(s, a, rng, M)
            t += 1
            truncated = (not terminated) and t >= R.max_steps
            o2 = M.obs_of[s2]
            a2 = 0
            if R.scheme == shaping.AHEAD and not terminated:
                boltzmann_row(theta, o2, 1.0, probs)
                a2 = sample_action(probs, rng.random())
            shaped, delta, tgt = shaping.shaped_td(
                R.scheme, r, R.gamma, terminated, phi_s[s], phi_s[s2], phi_sa[s, a], phi_sa[s2, a2],
                phi_prev, V[o], V[o2], R.phi_terminal)
            v_pi = boltzmann_row(theta, o, 1.0, probs)
            if sums.shape[0] > 0:
                diagnostics.add(sums, ep, delta, V[o], diagnostics.softmax_entropy(theta, o, 1.0, probs, v_pi),
                                shaped - r)
            actor_critic_update(theta, V, o, a, tgt, delta, R.lr_actor, R.lr_critic, probs, R.actor_update)
            ret += r
            shaped_ret += shaped
            if terminated or truncated:
                break
            if R.scheme != shaping.AHEAD:
                boltzmann_row(theta, o2, 1.0, probs)
                a2 = sample_action(probs, rng.random())
            phi_prev = phi_sa[s, a]
            s, o, a = s2, o2, a2
        curve_env_return[ep] = ret
        curve_shaped_return[ep] = shaped_ret
        curve_length[ep] = t
        curve_reached[ep] = terminated


def _first_action(run: run_.Run) -> int:
    """The action whose phi(s_0, a) is phi(s_-1, a_-1) at a first step, or -1 for phi = 0 there."""
    return run.env_spec.first_advice_action if run.scheme.lookback_start == "start_up" else -1


def train(env, scheme: potentials.Scheme | str, algo: AcTabularConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, evaluation: evaluation_.Plan | None = None) -> RunResult:
    """``train_run`` of a ``Run`` made from these objects (``scheme``: a ``potentials.Scheme`` or a
    scheme name, then with the env's built-in potential)."""
    return train_run(run_.of(env, scheme, algo, seed, episodes, evaluation), on_progress)


def rule_of(run: run_.Run, max_steps: int) -> Rule:
    """The compiled segment's ``Rule`` of a ``Run``."""
    algo, scheme = run.algo, run.scheme
    return Rule(shaping.scheme_id(scheme.name), float(algo.gamma), float(algo.lr_actor), float(algo.lr_critic),
                ACTOR_UPDATES.index(algo.actor_update), _first_action(run), float(scheme.terminal_potential),
                int(max_steps))


class _Tables:
    """theta[obs, a] (the softmax actor's preferences) and V[obs] (the critic), both 0 at start: what
    the greedy policy, the saved policy and the driver read."""

    extra_columns = ()

    def __init__(self, n_obs: int, n_actions: int):
        self.theta, self.V = np.zeros((n_obs, n_actions)), np.zeros(n_obs)

    def acting(self, done: int) -> np.ndarray:
        return self.theta

    def params(self, done: int) -> dict:
        return {"theta": self.theta.copy(), "V": self.V.copy()}

    def finish(self) -> dict:
        return {}

    def diagnostics(self, sums, curve):
        return diagnostics.means(sums, curve["length"])


class Compiled(_Tables):
    """AC-PBA's compiled segment over the env's outcome model, fed ``default_rng(seed)``."""

    def __init__(self, run: run_.Run, model: tabular.OutcomeModel):
        super().__init__(model.n_obs, model.n_actions)
        self.M = model.arrays
        self.phi_s, self.phi_sa = registry.potential_tables(run.env, run.scheme.potential, model)
        self.rule = rule_of(run, registry.time_limit(run.env))
        self.rng = np.random.default_rng(run.seed)

    def segment(self, first, count, curve, sums):
        segment(self.theta, self.V, self.rng, first, count, curve["env_return"], curve["shaped_return"],
                curve["length"], curve["reached_goal"], self.M, self.phi_s, self.phi_sa, self.rule, sums)


def train_run(run: run_.Run, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """Train a ``Run`` (``run.episodes`` episodes): the compiled loop over the env's tabular model,
    else the plain loop (``reference_run``); one curve row per episode."""
    model = run.env_spec.tabular_model(run.env) if run.env_spec.tabular_model else None
    if model is None:
        return reference_run(run, on_progress=on_progress)
    return driver.train(run, Compiled(run, model), on_progress)


def greedy(run: run_.Run, result: RunResult) -> tuple[Callable, Callable]:
    """The deterministic policy of a finished run: the argmax of theta per observation (and the
    identity for the env's actions)."""
    return evaluation_.greedy_table_policy(result.params["theta"]), lambda a: a


def values(run: run_.Run, result: RunResult) -> np.ndarray:
    """The critic's V per observation."""
    return result.params["V"]


def sampler(run: run_.Run, result: RunResult, rng: np.random.Generator) -> tuple[Callable, Callable]:
    """The softmax actor of a finished run, sampled with ``rng``."""
    return evaluation_.sampled_table_policy(evaluation_.softmax_rows(result.params["theta"]), rng), lambda a: a


def train_reference(env, scheme: potentials.Scheme | str, algo: AcTabularConfig, seed: int, episodes: int,
                    on_step: Callable[..., None] | None = None,
                    on_progress: Callable[[int], None] | None = None,
                    evaluation: evaluation_.Plan | None = None) -> RunResult:
    """``reference_run`` of a ``Run`` made from these objects."""
    return reference_run(run_.of(env, scheme, algo, seed, episodes, evaluation), on_step, on_progress)


def reference_run(run: run_.Run, on_step: Callable[..., None] | None = None,
                  on_progress: Callable[[int], None] | None = None) -> RunResult:
    """``Plain``, the same algorithm as a plain Python loop, under the driver."""
    return driver.train(run, Plain(run, on_step), on_progress)


class Plain(_Tables):
    """The same algorithm as a plain Python loop over the env's ``gymnasium.make`` (its spec's ``make``).

    The correctness oracle for the compiled loop, and the trainer of finite envs without a tabular
    model. One Generator per run, ``reset(seed=seed)``'s ``np_random``, drawn by env and agent
    alike in step order (so the compiled loop, fed ``default_rng(seed)``, makes the same draws).
    Potentials are called at every step with the step's observation and info. ``on_step(step)``
    gets a dict per step: obs, info, action, reward, next_obs, next_info, terminated, truncated
    and shaped_reward (r + F), to compare with wrappers.
    """

    def __init__(self, run: run_.Run, on_step: Callable[..., None] | None = None):
        self.run, self.on_step = run, on_step
        self.gym_env = run.env_spec.make(run.env)
        super().__init__(self.gym_env.observation_space.n, self.gym_env.action_space.n)
        self.probs = np.empty(self.gym_env.action_space.n)
        self.first_action = _first_action(run)
        self.obs, self.info = self.gym_env.reset(seed=run.seed)
        self.rng = self.gym_env.unwrapped.np_random

    def _phi(self, kind, o, info, a=None):  # this scheme's potential (0 if it uses the other kind)
        pot = self.run.scheme.potential
        if pot is None or pot.kind != kind:
            return 0.0
        return pot(o, info, a)

    def segment(self, first, count, curve, sums):
        run, gym_env, rng, theta, V, probs, phi, on_step = (self.run, self.gym_env, self.rng, self.theta, self.V,
                                                           self.probs, self._phi, self.on_step)
        scheme, algo = run.scheme, run.algo
        code, gamma = shaping.scheme_id(scheme.name), algo.gamma
        first_action = self.first_action
        actor_update = ACTOR_UPDATES.index(algo.actor_update)
        boltzmann = boltzmann_row.py_func
        sample = sample_action.py_func
        update = actor_critic_update.py_func
        rule = shaping.shaped_td.py_func
        add, entropy = diagnostics.add.py_func, diagnostics.softmax_entropy.py_func
        for ep in range(first, first + count):
            if ep:
                self.obs, self.info = gym_env.reset()
            o, info = self.obs, self.info
            boltzmann(theta, o, 1.0, probs)
            a = sample(probs, rng.random())
            phi_prev = phi("action", o, info, first_action) if first_action >= 0 else 0.0
            ret, shaped_ret, t = 0.0, 0.0, 0
            while True:
                info_s = info
                o2, r, terminated, truncated, info = gym_env.step(a)
                t += 1
                a2 = 0
                if code == shaping.AHEAD and not terminated:
                    boltzmann(theta, o2, 1.0, probs)
                    a2 = sample(probs, rng.random())
                phi_sa = phi("action", o, info_s, a)
                # Potentials are never evaluated at a terminal state (shaped_td takes them as 0 there).
                phi_next = 0.0 if terminated else phi("state", o2, info)
                phi_next_sa = 0.0 if terminated or code != shaping.AHEAD else phi("action", o2, info, a2)
                shaped, delta, tgt = rule(code, float(r), gamma, terminated, phi("state", o, info_s), phi_next,
                                          phi_sa, phi_next_sa, phi_prev, V[o], V[o2], scheme.terminal_potential)
                if on_step is not None:
                    on_step(dict(obs=o, info=info_s, action=a, reward=r, next_obs=o2, next_info=info,
                                 terminated=terminated, truncated=truncated, shaped_reward=shaped))
                v_pi = boltzmann(theta, o, 1.0, probs)
                if sums.shape[0]:
                    add(sums, ep, delta, V[o], entropy(theta, o, 1.0, probs, v_pi), shaped - r)
                update(theta, V, o, a, tgt, delta, algo.lr_actor, algo.lr_critic, probs, actor_update)
                ret += r
                shaped_ret += shaped
                if terminated or truncated:
                    break
                if code != shaping.AHEAD:
                    boltzmann(theta, o2, 1.0, probs)
                    a2 = sample(probs, rng.random())
                phi_prev = phi_sa
                o, a = o2, a2
            set_row(curve, ep, ret, shaped_ret, t, terminated)

    def finish(self) -> dict:
        self.gym_env.close()
        return {}
