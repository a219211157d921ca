"""Tabular Q-learning, SARSA and Expected SARSA with advice (Wiewiora, Cottrell & Elkan 2003), DPBA and
PIES, on any finite env: the compiled segment and its plain reference.

One Q-table over observations, Q0 from ``algo.q_init`` (0, Phi(s) or phi(s, a)). Per step, with
epsilon_k = epsilon + (epsilon_final - epsilon) * k / E in episode k of E:

1. execute a, observe r, s' (terminated or not);
2. SARSA, and every learner under DPBA / PIES: draw the next behaviour action a' at s' now, from
   the tables before this step's update (at termination nothing is drawn); Expected SARSA: take
   the behaviour policy pi(.|s') now, from the tables before this step's update;
3. DPBA, and PIES while xi_k > 0: the learned potential by SARSA on -R' (Harutyunyan et al. 2015,
   eqs. 9-12): Phi(s,a) += advice_lr * (-R'(s,a,s') + gamma*Phi(s',a') - Phi(s,a)), Phi(terminal) = 0;
4. Q(s,a) += lr * delta, delta = r + F + gamma*B - Q(s,a) from ``shaping.shaped_td`` (Q(terminal)
   = 0), where the bootstrap B (the spec's ``variant``) is Q(s',b) with b the first argmax of Q(s',.)
   (Q-learning; ``ahead``: of (Q + phi)(s',.), no random draw), Q(s',a') (SARSA), or
   sum_b pi(b|s') Q(s',b) (Expected SARSA, van Seijen et al. 2009), and F is
   ``none``/``pies`` 0; ``pbrs`` gamma*Phi(s') - Phi(s); ``ahead`` gamma*phi(s',b) - phi(s,a)
   (Expected SARSA: gamma*sum_b pi(b|s') phi(s',b) - phi(s,a)); ``back`` phi(s,a) -
   phi(s_-1,a_-1)/gamma (0 before the first step); ``dpba`` gamma*Phi_{t+1}(s',a') - Phi_t(s,a)
   with the sampled a' for every learner (Expected SARSA too: DPBA's F is defined on the
   transition taken, and its Phi learns from that a');
5. Q-learning and Expected SARSA (not DPBA / PIES): draw a' after the update (van Seijen et al.'s
   order), so their random stream is Q-learning's.

Actions are drawn from the acting values: Q(o,.) (``none``, ``pbrs``, ``back``, ``dpba`` with
``scheme.acts_on=q``, eq. 17 with Phi0 = 0, "uncorrected"), Q(o,.) + phi(s,.) (``ahead``, biased
action selection), Q + Phi (``dpba`` with ``acts_on=q_plus_phi``, "corrected"), Q - xi_k Phi
(``pies``, xi_k = max(0, 1 - k / scheme.xi_episodes)); Expected SARSA's pi is the distribution
drawn from (``behaviour_probs``). Epsilon-greedy draws two uniforms per action (explore or not,
then the random action or the tie among greedy actions: ties, values within ``TIE_RTOL`` of the
largest, broken uniformly), so agents whose values tie differently still read the same stream;
Boltzmann draws one.

Two implementations consume one numpy Generator in the same order and use the same arithmetic:
``Compiled``, over the env's tabular model, and ``Plain``, a plain loop over the gymnasium env
(the oracle, and the trainer of finite envs without a model); ``pba_bench.trainers.driver`` runs
either. Tests prove them equal.
"""

from __future__ import annotations

import math
from collections import namedtuple
from collections.abc import Callable

import numba
import numpy as np

from pba_bench import potentials, schemes, shaping
from pba_bench.config import Plain
from pba_bench.envs import registry
from pba_bench.envs import tabular
from pba_bench.errors import ConfigError
from pba_bench.trainers import diagnostics, driver, evaluation as evaluation_
from pba_bench.trainers import run as run_
from pba_bench.trainers.result import RunResult, set_row
from pba_bench.trainers.tabular_policy import boltzmann_row, sample_action
from pba_bench.trainers.td_control import BOOTSTRAPS, EXPLORATIONS, Q_INITS, TdControlConfig

START_GREEDY = "start_greedy"  # a curve column: the greedy action at the run's first start after each episode
SCHEMES = schemes.NAMES  # the loop's scheme codes: indices into it
NONE, PBRS, AHEAD, BACK, DPBA, PIES = (SCHEMES.index(n) for n in ("none", "pbrs", "ahead", "back", "dpba", "pies"))
EPSILON_GREEDY, BOLTZMANN = range(len(EXPLORATIONS))
MAX, SAMPLE, EXPECTED = range(len(BOOTSTRAPS))
# Greedy actions are those within this (relative, at least absolute) distance of the largest value:
# two agents whose tables differ by a potential (Q' = Q + Phi, Wiewiora's equivalences) hold equal
# values up to rounding, and an exact tie in one may be a 1-ulp gap in the other.
TIE_RTOL = 1e-9

# What the compiled loop reads: the tables it updates or looks up, the rule (the model: ``tabular.Arrays``).
Tables = namedtuple("Tables", "Q Phi phi_s phi_sa advice")
Rule = namedtuple("Rule", "bootstrap scheme td_code learned gamma lr exploration temperature epsilon epsilon_final "
                          "episodes max_steps advice_lr corrected xi_episodes")
Trace = namedtuple("Trace", "obs action dq dphi")  # one entry per update (recording runs only)


@numba.njit(cache=True)
def acting_values(Q, o, extra, e, weight, out):
    """out[0, :] = Q[o, :] + weight * extra[e, :]; exactly Q[o, :] for weight 0."""
    for b in range(Q.shape[1]):
        out[0, b] = Q[o, b] + weight * extra[e, b] if weight != 0.0 else Q[o, b]


@numba.njit(cache=True)
def first_argmax(values):
    """The first index of the largest entry of ``values[0, :]`` (no random draw)."""
    best = 0
    for b in range(1, values.shape[1]):
        if values[0, b] > values[0, best]:
            best = b
    return best


@numba.njit(cache=True)
def greedy_floor(values):
    """The least of the acting values ``values[0, :]`` that counts as greedy: within ``TIE_RTOL`` of
    the largest (relative, at least absolute)."""
    m = values[0, 0]
    for b in range(1, values.shape[1]):
        if values[0, b] > m:
            m = values[0, b]
    return m - TIE_RTOL * max(1.0, abs(m))


@numba.njit(cache=True)
def choose(values, exploration, epsilon, temperature, rng, probs):
    """An action from the acting values ``values[0, :]``: epsilon-greedy (two uniforms: u < epsilon
    explores with the action floor(v * n); else the floor(v * m)-th of the m greedy actions, those
    within ``TIE_RTOL`` of the largest value) or Boltzmann (softmax(values / temperature), one uniform)."""
    n = values.shape[1]
    if exploration == BOLTZMANN:
        boltzmann_row(values, 0, temperature, probs)
        return sample_action(probs, rng.random())
    u = rng.random()
    v = rng.random()
    if u < epsilon:
        return min(int(v * n), n - 1)
    low = greedy_floor(values)
    ties = 0
    for b in range(n):
        if values[0, b] >= low:
            ties += 1
    pick = min(int(v * ties), ties - 1)
    for b in range(n):
        if values[0, b] >= low:
            if pick == 0:
                return b
            pick -= 1
    return n - 1


@numba.njit(cache=True)
def epsilon_entropies(epsilon, entropies):
    """entropies[m] = the entropy (nats) of epsilon-greedy over n = len - 1 actions with m greedy
    ones (epsilon / n on every action, (1 - epsilon) / m more on each greedy one), m = 1..n: once
    per episode, so that a step looks its entropy up instead of taking logarithms."""
    n = entropies.shape[0] - 1
    other = epsilon / n
    for m in range(1, n + 1):
        greedy = other + (1.0 - epsilon) / m
        h = -m * greedy * math.log(greedy)
        if m < n and other > 0.0:
            h -= (n - m) * other * math.log(other)
        entropies[m] = h


@numba.njit(cache=True)
def behaviour_entropy(values, exploration, temperature, probs, entropies):
    """The entropy (nats) of the distribution ``choose`` draws from at the acting values ``values[0, :]``:
    softmax(values / temperature) (``probs``: scratch), or epsilon-greedy's with as many greedy
    actions as ``choose`` counts (``entropies``: this episode's ``epsilon_entropies``)."""
    if exploration == BOLTZMANN:
        return diagnostics.softmax_entropy(values, 0, temperature, probs, boltzmann_row(values, 0, temperature, probs))
    low = greedy_floor(values)
    ties = 0
    for b in range(values.shape[1]):
        if values[0, b] >= low:
            ties += 1
    return entropies[ties]


@numba.njit(cache=True)
def acting_weight(scheme, corrected, xi):
    """The weight of the learned potential Phi in the acting values (``ahead`` adds phi instead)."""
    if scheme == DPBA:
        return 1.0 if corrected else 0.0
    if scheme == PIES:
        return -xi
    return 0.0


@numba.njit(cache=True)
def episode_rates(rule, ep):
    """(epsilon, xi) of episode ``ep``: epsilon linear from ``epsilon`` to ``epsilon_final`` over the
    run's episodes, PIES's xi linear from 1 to 0 over ``xi_episodes`` (0 for other schemes)."""
    eps = rule.epsilon + (rule.epsilon_final - rule.epsilon) * ep / rule.episodes
    xi = max(0.0, 1.0 - ep / rule.xi_episodes) if rule.scheme == PIES else 0.0
    return eps, xi


@numba.njit(cache=True)
def behaviour_probs(values, exploration, epsilon, temperature, probs):
    """probs[:] = the distribution ``choose`` draws from at the acting values ``values[0, :]``:
    epsilon / n + (1 - epsilon) / m on each of the m greedy actions (within ``TIE_RTOL`` of the
    largest), epsilon / n on the others; or softmax(values / temperature). Expected SARSA's pi."""
    n = values.shape[1]
    if exploration == BOLTZMANN:
        boltzmann_row(values, 0, temperature, probs)
        return
    low = greedy_floor(values)
    ties = 0
    for b in range(n):
        if values[0, b] >= low:
            ties += 1
    other = epsilon / n
    greedy = other + (1.0 - epsilon) / ties
    for b in range(n):
        probs[b] = greedy if values[0, b] >= low else other


@numba.njit(cache=True)
def expected_value(probs, table, row):
    """sum_b probs[b] * table[row, b], summed in action order (the compiled loop and its reference alike)."""
    total = 0.0
    for b in range(table.shape[1]):
        total += probs[b] * table[row, b]
    return total


@numba.njit(cache=True)
def _acting_at(T, s, o, scheme, weight, vals):
    """vals[0, :] = the acting values at state s, observed as o: Q + phi(s, .) for ``ahead``, else
    Q + weight * Phi (``acting_weight``)."""
    if scheme == AHEAD:
        acting_values(T.Q, o, T.phi_sa, s, 1.0, vals)
    else:
        acting_values(T.Q, o, T.Phi, o, weight, vals)


@numba.njit(cache=True)
def _act(T, s, o, scheme, weight, rule, eps, rng, vals, probs):
    _acting_at(T, s, o, scheme, weight, vals)
    return choose(vals, rule.exploration, eps, rule.temperature, rng, probs)


@numba.njit(cache=True)
def segment(T, M, R, rng, first, count, env_return, shaped_return, length, reached, start_greedy, first_start,
            trace, k, sums):
    """Episodes ``first .. first + count - 1`` over the outcome model ``M`` (``tabular.Arrays``),
    updating the ``Tables`` in place and filling the curve's rows; records updates into ``trace``
    from index ``k`` on when it is not empty; returns the next index."""
    n_actions = T.Q.shape[1]
    vals = np.empty((1, n_actions))
    probs = np.empty(n_actions)
    pi = np.empty(n_actions)
    spare, entropies = np.empty(n_actions), np.zeros(n_actions + 1)
    record = sums.shape[0] > 0
    early = R.bootstrap == SAMPLE or R.learned  # a' drawn before the update
    for ep in range(first, first + count):
        eps, xi = episode_rates(R, ep)
        w = acting_weight(R.scheme, R.corrected, xi)
        s = tabular.start_in(rng, M)
        if ep == 0:
            first_start[0] = s
        o = M.obs_of[s]
        a = _act(T, s, o, R.scheme, w, R, eps, rng, vals, probs)
        h = 0.0
        if record:
            epsilon_entropies(eps, entropies)
            h = behaviour_entropy(vals, R.exploration, R.temperature, spare, entropies)
        phi_prev = 0.0
        ret = 0.0
        shaped_ret = 0.0
        t = 0
        while True:
            j = tabular.outcome_in(s, a, rng, M)
            s2, r, terminated = M.next_state[s, a, j], M.reward[s, a, j], M.terminated[s, a, j]
            t += 1
            o2 = M.obs_of[s2]
            a2 = 0
            h2 = 0.0
            if not terminated and early:
                a2 = _act(T, s2, o2, R.scheme, w, R, eps, rng, vals, probs)
                if record:
                    h2 = behaviour_entropy(vals, R.exploration, R.temperature, spare, entropies)
            if R.bootstrap == EXPECTED and not terminated:  # pi(.|s') of the tables before this step's update
                _acting_at(T, s2, o2, R.scheme, w, vals)
                behaviour_probs(vals, R.exploration, eps, R.temperature, pi)
            dphi = 0.0
            if R.learned:
                phi_now = T.Phi[o, a]  # Phi_t(s, a)
                if R.scheme == DPBA or xi > 0.0:
                    phi_next = 0.0 if terminated else T.Phi[o2, a2]
                    dphi = R.advice_lr * (-T.advice[s, a, j] + R.gamma * phi_next - phi_now)
                    T.Phi[o, a] += dphi
                phi_next_sa = T.Phi[o2, a2]  # Phi_{t+1}(s', a'); shaped_td takes 0 at termination
                if R.bootstrap == SAMPLE:
                    v_next = T.Q[o2, a2]
                elif R.bootstrap == MAX:
                    acting_values(T.Q, o2, T.Phi, o2, 0.0, vals)
                    v_next = T.Q[o2, first_argmax(vals)]
                else:
                    v_next = 0.0 if terminated else expected_value(pi, T.Q, o2)
            else:
                phi_now = T.phi_sa[s, a]
                if R.bootstrap == EXPECTED:
                    v_next = 0.0 if terminated else expected_value(pi, T.Q, o2)
                    phi_next_sa = 0.0 if terminated else expected_value(pi, T.phi_sa, s2)
                else:
                    if R.bootstrap == SAMPLE:
                        b = a2
                    else:
                        acting_values(T.Q, o2, T.phi_sa, s2, 1.0 if R.scheme == AHEAD else 0.0, vals)
                        b = first_argmax(vals)
                    v_next = T.Q[o2, b]
                    phi_next_sa = T.phi_sa[s2, b]
            shaped, delta, _ = shaping.shaped_td(R.td_code, r, R.gamma, terminated, T.phi_s[s], T.phi_s[s2], phi_now,
                                                 phi_next_sa, phi_prev, T.Q[o, a], v_next)
            if record:
                diagnostics.add(sums, ep, delta, diagnostics.row_max(T.Q, o), h, shaped - r)
            dq = R.lr * delta
            T.Q[o, a] += dq
            if trace.obs.size > 0:
                trace.obs[k] = o
                trace.action[k] = a
                trace.dq[k] = dq
                trace.dphi[k] = dphi
                k += 1
            ret += r
            shaped_ret += shaped
            if terminated or t >= R.max_steps:
                break
            if not early:
                a2 = _act(T, s2, o2, R.scheme, w, R, eps, rng, vals, probs)
                if record:
                    h2 = behaviour_entropy(vals, R.exploration, R.temperature, spare, entropies)
            phi_prev = T.phi_sa[s, a]
            s, o, a, h = s2, o2, a2, h2
        env_return[ep] = ret
        shaped_return[ep] = shaped_ret
        length[ep] = t
        reached[ep] = terminated
        start_greedy[ep] = _greedy_at(T, first_start[0], M.obs_of[first_start[0]], R, ep + 1, vals)
    return k


@numba.njit(cache=True)
def _greedy_at(T, s, o, R, ep, vals):
    """The first argmax of the acting values at state s (observed as o) for episode ``ep``."""
    _acting_at(T, s, o, R.scheme, acting_weight(R.scheme, R.corrected, episode_rates(R, ep)[1]), vals)
    return first_argmax(vals)


def rule_of(run: run_.Run) -> Rule:
    """The compiled loop's rule of a ``Run``: the bootstrap from its spec's ``variant``, the td form
    of F from its scheme's spec."""
    algo, scheme = run.algo, run.scheme
    spec = schemes.spec(scheme.name)
    return Rule(BOOTSTRAPS.index(run.algo_spec.variant), SCHEMES.index(scheme.name), spec.td_code, spec.learned,
                float(algo.gamma), float(algo.lr), EXPLORATIONS.index(algo.exploration), float(algo.temperature),
                float(algo.epsilon), float(algo.epsilon_final), int(run.episodes), registry.time_limit(run.env),
                float(scheme.advice_lr), scheme.acts_on == "q_plus_phi", int(scheme.xi_episodes))


def observation_tables(env, scheme: potentials.Scheme, q_init: str, model) -> tuple[np.ndarray | None, bool]:
    """Q0's potential per observation for ``algo.q_init`` (None for ``zero``), tabulated over the
    model's states, and whether the states that share an observation share its values."""
    kind = {"potential": "state", "action_potential": "action"}.get(q_init)
    if kind is None:
        return None, True
    per_obs, consistent = registry.observation_table(env, scheme.init_potential(kind), model)
    per_obs = per_obs[:, None] if kind == "state" else per_obs
    return np.broadcast_to(per_obs, (model.n_obs, model.n_actions)).copy(), consistent


def check_q_init(cfg: Plain) -> None:
    """``ConfigError`` unless ``algo.q_init`` (both non-zero ones for ``experiment=wiewiora_equivalence``)
    has its potential and, on an env with a tabular model, one value per observation (on the
    aliased gridworld two states share one); part of validation."""
    inits = Q_INITS[1:] if cfg.task == "wiewiora_equivalence" else (cfg.algo.q_init,)
    if inits == ("zero",):
        return
    env_spec = registry.spec(cfg.env.name)
    env = env_spec.schema(**cfg.env)
    scheme = potentials.from_config(cfg.scheme, cfg.env.name)
    model = env_spec.tabular_model(env) if env_spec.tabular_model else None
    for q_init in inits:
        kind = "state" if q_init == "potential" else "action"
        if model is None:
            scheme.init_potential(kind)
        elif not observation_tables(env, scheme, q_init, model)[1]:
            key = f"scheme.{kind}_potential"
            raise ConfigError(f"{key}={cfg.scheme[f'{kind}_potential']} is not allowed with algo.q_init={q_init}: it "
                              "differs between states that share an observation, and Q0 needs one value per observation")


def _acting_table(Q, Phi, phi_obs_sa, scheme: int, corrected: bool, xi: float) -> np.ndarray:
    """What the greedy policy takes the argmax of, per observation: Q, Q + phi (``ahead``), Q + Phi
    (corrected DPBA) or Q - xi Phi (PIES)."""
    if scheme == AHEAD:
        return Q + phi_obs_sa
    weight = acting_weight.py_func(scheme, corrected, xi)
    return Q + weight * Phi if weight != 0.0 else Q.copy()


class _Learner:
    """What the driver reads of a TD-control run: Q, Phi (DPBA / PIES), phi(o, .) for ``ahead``'s
    greedy policy, the rule; ``start_greedy`` is a curve column."""

    extra_columns = (START_GREEDY,)

    def acting(self, done: int) -> np.ndarray:
        xi = episode_rates.py_func(self.rule, done)[1]
        return _acting_table(self.Q, self.Phi, self.phi_obs_sa, self.rule.scheme, self.rule.corrected, xi)

    def params(self, done: int) -> dict:
        """Q, the acting values the greedy policy plays after ``done`` episodes, and Phi (DPBA / PIES): copies."""
        params = {"Q": self.Q.copy(), "acting": self.acting(done)}
        if self.rule.learned:
            params["Phi"] = self.Phi.copy()
        return params

    def finish(self) -> dict:
        return {}

    def diagnostics(self, sums, curve) -> dict[str, np.ndarray] | None:
        """The per-episode means, with the episode's epsilon where it is scheduled (epsilon-greedy)."""
        out = diagnostics.means(sums, curve["length"])
        if out is not None and self.rule.exploration == EPSILON_GREEDY:
            out["exploration"] = np.array([episode_rates.py_func(self.rule, ep)[0] for ep in range(self.rule.episodes)])
        return out


class Compiled(_Learner):
    """The compiled segment over the env's outcome model, fed ``default_rng(seed)``; ``record`` keeps
    every update (see ``train_run``)."""

    def __init__(self, run: run_.Run, model: tabular.OutcomeModel, record: bool = False):
        self.rule = rule_of(run)
        scheme = run.scheme
        phi_s, phi_sa = registry.potential_tables(run.env, scheme.potential, model)
        self.Q = np.zeros((model.n_obs, model.n_actions))
        init, _ = observation_tables(run.env, scheme, run.algo.q_init, model)
        if init is not None:
            self.Q += init
        advice = np.zeros(model.next_state.shape)
        if scheme.learned:
            for s, a, j in np.ndindex(*advice.shape):
                if j < model.n_outcomes[s, a]:
                    advice[s, a, j] = scheme.advice(int(model.obs_of[s]), int(a),
                                                    int(model.obs_of[model.next_state[s, a, j]]))
        self.Phi = np.zeros_like(self.Q)
        self.T = Tables(self.Q, self.Phi, phi_s, phi_sa, advice)
        self.M = model.arrays
        size = run.episodes * self.rule.max_steps if record else 0
        self.record = record
        self.trace = Trace(np.zeros(size, np.int64), np.zeros(size, np.int64), np.zeros(size), np.zeros(size))
        self.phi_obs_sa = np.zeros_like(self.Q)
        self.phi_obs_sa[model.obs_of] = phi_sa
        self.rng = np.random.default_rng(run.seed)
        self.first_start = np.zeros(1, np.int64)  # the state the run's first episode starts in
        self.k = 0

    def segment(self, first, count, curve, sums):
        self.k = segment(self.T, self.M, self.rule, self.rng, first, count, curve["env_return"], curve["shaped_return"],
                         curve["length"], curve["reached_goal"], curve[START_GREEDY], self.first_start, self.trace,
                         self.k, sums)

    def finish(self) -> dict:
        if not self.record:
            return {}
        k, trace = self.k, self.trace
        return dict(trace_obs=trace.obs[:k], trace_action=trace.action[:k], trace_dq=trace.dq[:k],
                    trace_dphi=trace.dphi[:k])


def train(env, scheme: potentials.Scheme | str, algo: TdControlConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, evaluation: evaluation_.Plan | None = None,
          record: bool = False) -> RunResult:
    """``train_run`` of a ``Run`` made from these objects (``record``: see ``train_run``)."""
    return train_run(run_.of(env, scheme, algo, seed, episodes, evaluation), on_progress, record)


def train_run(run: run_.Run, on_progress: Callable[[int], None] | None = None, record: bool = False) -> RunResult:
    """Train a ``Run``: the compiled loop over the env's tabular model, else ``reference_run``. One curve
    row per episode, with the column ``start_greedy``: the first argmax of the acting values, after
    the episode, at the state the run's first episode started in; ``params``: Q, Phi (DPBA / PIES) and ``acting`` (what the greedy policy plays).
    ``record`` (compiled only) keeps every update in ``params``: trace_obs, trace_action, trace_dq
    (lr * delta) and trace_dphi (the change of Phi at the same entry)."""
    model = run.env_spec.tabular_model(run.env) if run.env_spec.tabular_model else None
    if model is None:
        if record:
            raise ValueError(f"env={run.env.name}: recording updates needs a compiled tabular model")
        return reference_run(run, on_progress)
    return driver.train(run, Compiled(run, model, record), on_progress)


def reference_run(run: run_.Run, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """``Plain`` under the driver."""
    return driver.train(run, Plain(run), on_progress)


class Plain(_Learner):
    """The same learner as a plain Python loop over the env's ``gymnasium.make``: the oracle of the
    compiled loop and the trainer of finite envs without a tabular model. One Generator per run,
    ``reset(seed=seed)``'s ``np_random``, drawn by env and agent in step order. Potentials are called
    with the step's observation and info, the advice reward with (obs, action, next_obs); Q0's
    potential per observation with info = {}."""

    def __init__(self, run: run_.Run):
        self.run, self.rule = run, rule_of(run)
        scheme = run.scheme
        self.gym_env = run.env_spec.make(run.env)
        n_obs, n_actions = self.gym_env.observation_space.n, self.gym_env.action_space.n
        self.Q = np.zeros((n_obs, n_actions))
        if run.algo.q_init != "zero":
            init = scheme.init_potential("state" if run.algo.q_init == "potential" else "action")
            for o in range(n_obs):
                self.Q[o] += init(o, {}) if init.kind == "state" else [init(o, {}, b) for b in range(n_actions)]
        self.Phi = np.zeros_like(self.Q)
        self.phi_obs_sa = np.zeros_like(self.Q)  # ahead: phi(o, .) as last seen at o (0 where never seen)
        self.vals, self.probs, self.pi = np.empty((1, n_actions)), np.empty(n_actions), np.empty(n_actions)
        self.spare, self.entropies = np.empty(n_actions), np.zeros(n_actions + 1)
        self.obs, self.info = self.gym_env.reset(seed=run.seed)
        self.start_obs, self.start_info = self.obs, self.info  # the greedy action at the first start is a curve column
        self.rng = self.gym_env.unwrapped.np_random

    def _phi(self, kind, o, info, a=None):  # this scheme's potential (0 if it takes the other kind, or none)
        pot = self.run.scheme.potential
        if pot is None or pot.kind != kind:
            return 0.0
        return pot(o, info, a)

    def _row(self, o, info):  # phi(o, .) as a (1, n_actions) table, for acting on Q + phi
        self.phi_obs_sa[o] = [self._phi("action", o, info, b) for b in range(self.Q.shape[1])]
        return self.phi_obs_sa[o:o + 1]

    def _acting_at(self, o, info, w):  # self.vals = the acting values at o
        if self.rule.scheme == AHEAD:
            acting_values.py_func(self.Q, o, self._row(o, info), 0, 1.0, self.vals)
        else:
            acting_values.py_func(self.Q, o, self.Phi, o, w, self.vals)

    def _act(self, o, info, w, eps):
        self._acting_at(o, info, w)
        return choose.py_func(self.vals, self.rule.exploration, eps, self.rule.temperature, self.rng, self.probs)

    def segment(self, first, count, curve, sums):
        rule, gym_env, Q, Phi, vals, pi = self.rule, self.gym_env, self.Q, self.Phi, self.vals, self.pi
        scheme, phi, act = self.run.scheme, self._phi, self._act
        act_values, argmax = acting_values.py_func, first_argmax.py_func
        rule_td, rates, weight_of = shaping.shaped_td.py_func, episode_rates.py_func, acting_weight.py_func
        probs_of, expect = behaviour_probs.py_func, expected_value.py_func
        code, learned = rule.td_code, rule.learned
        add, row_max, entropy_of = diagnostics.add.py_func, diagnostics.row_max.py_func, behaviour_entropy.py_func
        spare, entropies = self.spare, self.entropies
        early = rule.bootstrap == SAMPLE or learned
        for ep in range(first, first + count):
            if ep:
                self.obs, self.info = gym_env.reset()
            o, info = self.obs, self.info
            eps, xi = rates(rule, ep)
            w = weight_of(rule.scheme, rule.corrected, xi)
            a = act(o, info, w, eps)
            epsilon_entropies.py_func(eps, entropies)
            h = entropy_of(vals, rule.exploration, rule.temperature, spare, entropies)
            phi_prev, ret, shaped_ret, t = 0.0, 0.0, 0.0, 0
            while True:
                info_s = info
                o2, r, terminated, truncated, info = gym_env.step(a)
                t += 1
                a2, h2 = 0, 0.0
                if not terminated and early:
                    a2 = act(o2, info, w, eps)
                    h2 = entropy_of(vals, rule.exploration, rule.temperature, spare, entropies)
                if rule.bootstrap == EXPECTED and not terminated:  # pi(.|s') of the tables before the update
                    self._acting_at(o2, info, w)
                    probs_of(vals, rule.exploration, eps, rule.temperature, pi)
                if learned:
                    phi_now = Phi[o, a]
                    if rule.scheme == DPBA or xi > 0.0:
                        phi_next = 0.0 if terminated else Phi[o2, a2]
                        Phi[o, a] += rule.advice_lr * (-scheme.advice(o, a, o2) + rule.gamma * phi_next - phi_now)
                    phi_next_sa = Phi[o2, a2]
                    if rule.bootstrap == SAMPLE:
                        v_next = Q[o2, a2]
                    elif rule.bootstrap == MAX:
                        act_values(Q, o2, Phi, o2, 0.0, vals)
                        v_next = Q[o2, argmax(vals)]
                    else:
                        v_next = 0.0 if terminated else expect(pi, Q, o2)
                else:
                    phi_now = phi("action", o, info_s, a)
                    if rule.bootstrap == EXPECTED:
                        v_next = 0.0 if terminated else expect(pi, Q, o2)
                        # the row _acting_at just read (ahead); potentials are never evaluated at a terminal state
                        phi_next_sa = 0.0 if terminated or code != AHEAD else expect(pi, self.phi_obs_sa, o2)
                    else:
                        if rule.bootstrap == SAMPLE:
                            b = a2
                        elif rule.scheme == AHEAD and not terminated:
                            act_values(Q, o2, self._row(o2, info), 0, 1.0, vals)
                            b = argmax(vals)
                        else:
                            act_values(Q, o2, Phi, o2, 0.0, vals)
                            b = argmax(vals)
                        v_next = Q[o2, b]
                        # Potentials are never evaluated at a terminal state (shaped_td takes them as 0 there).
                        phi_next_sa = 0.0 if terminated or code != AHEAD else phi("action", o2, info, b)
                phi_next = 0.0 if terminated else phi("state", o2, info)
                shaped, delta, _ = rule_td(code, float(r), rule.gamma, terminated, phi("state", o, info_s), phi_next,
                                           phi_now, phi_next_sa, phi_prev, Q[o, a], v_next)
                if sums.shape[0]:
                    add(sums, ep, delta, row_max(Q, o), h, shaped - r)
                Q[o, a] += rule.lr * delta
                ret += r
                shaped_ret += shaped
                if terminated or truncated:
                    break
                if not early:
                    a2 = act(o2, info, w, eps)
                    h2 = entropy_of(vals, rule.exploration, rule.temperature, spare, entropies)
                phi_prev = phi("action", o, info_s, a)
                o, a, h = o2, a2, h2
            set_row(curve, ep, ret, shaped_ret, t, terminated)
            self._acting_at(self.start_obs, self.start_info, weight_of(rule.scheme, rule.corrected, rates(rule, ep + 1)[1]))
            curve[START_GREEDY][ep] = argmax(vals)

    def finish(self) -> dict:
        self.gym_env.close()
        return {}


def greedy(run: run_.Run, result: RunResult) -> tuple[Callable, Callable]:
    """The deterministic policy of a finished run: the first argmax of its acting values per
    observation (and the identity for the env's actions)."""
    return evaluation_.greedy_table_policy(result.params["acting"]), lambda a: a


def values(run: run_.Run, result: RunResult) -> np.ndarray:
    """max_a of the acting values per observation (what the greedy policy maximises)."""
    return result.params["acting"].max(axis=1)


def sampler(run: run_.Run, result: RunResult, rng: np.random.Generator) -> tuple[Callable, Callable]:
    """The behaviour policy of a finished run's acting values, sampled with ``rng``: epsilon-greedy
    at ``algo.epsilon_final`` (ties shared as in training) or Boltzmann at ``algo.temperature``."""
    acting = result.params["acting"]
    algo = run.algo
    if algo.exploration == "boltzmann":
        probs = evaluation_.softmax_rows(acting, algo.temperature)
    else:
        ties = acting >= np.array([greedy_floor.py_func(acting[o:o + 1]) for o in range(len(acting))])[:, None]
        probs = algo.epsilon_final / acting.shape[1] + (1.0 - algo.epsilon_final) * ties / ties.sum(axis=1, keepdims=True)
    return evaluation_.sampled_table_policy(probs, rng), lambda a: a
