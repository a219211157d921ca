"""Tabular soft Q-learning with PBRS on the observations of any finite env (paper Sec. IV, eqs. 6-11).

V(o) = alpha * log sum_a exp(Q(o,a)/alpha); Boltzmann policy pi(a|o) = exp((Q(o,a) - V(o))/alpha);
update Q(o,a) += lr * (r + F + gamma*V(o') - Q(o,a)) with V(terminal) := 0 and F from
``shaping.shaped_td`` (``none`` or ``pbrs``). ``q_init=potential`` starts from Q0 + phi(s), the
agent Prop. 2 says learns exactly like the PBRS agent started from Q0.

Per step: draw a ~ pi(.|o) from the current table, execute it, update. Compiled with numba over
the env's tabular model (``pba_bench.envs.tabular``), sharing the policy helpers with the
actor-critic; ``train_reference`` is the plain loop over the gymnasium env (the oracle, and the
trainer of finite envs without a model).
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Callable
from dataclasses import replace

import numba
import numpy as np

from pba_bench import potentials, schemes, shaping
from pba_bench.config import Plain
from pba_bench.envs import registry, tabular
from pba_bench.errors import ConfigError
from pba_bench.trainers import diagnostics, driver, evaluation as evaluation_
from pba_bench.trainers import run as run_
from pba_bench.trainers import traces
from pba_bench.trainers.result import RunResult, set_row
from pba_bench.trainers.soft_q import SoftQConfig
from pba_bench.trainers.tabular_policy import boltzmann_row, sample_action

# What the compiled segment reads besides the tables and the model: the run's rule.
Rule = namedtuple("Rule", "scheme gamma alpha lr terminal_potential max_steps")


@numba.njit(cache=True)
def segment(Q, rng, first, count, curve_env_return, curve_shaped_return, curve_length, curve_reached, M, phi_s, R,
            trace_o, trace_a, trace_dq, trace_start, sums):
    """Episodes ``first .. first + count - 1`` of soft Q-learning over the outcome model ``M``
    (``tabular.Arrays``), updating Q in place; recording updates from ``trace_start`` on when the
    trace arrays are not empty. Returns the number of updates recorded so far."""
    probs = np.empty(Q.shape[1])
    spare = np.empty(Q.shape[1])
    k = trace_start
    for ep in range(first, first + count):
        s = tabular.start_in(rng, M)
        ret = 0.0
        shaped_ret = 0.0
        t = 0
        while True:
            o = M.obs_of[s]
            v_o = boltzmann_row(Q, o, R.alpha, probs)
            a = sample_action(probs, rng.random())
            s2, r, terminated = tabular.step_in(s, a, rng, M)
            t += 1
            # V(terminal) := 0 always; phi(terminal) is ``terminal_potential`` (0 by convention;
            # the Prop. 2 experiment sets it non-zero to show why the convention is needed).
            v_next = 0.0 if terminated else boltzmann_row(Q, M.obs_of[s2], R.alpha, spare)
            phi_next = R.terminal_potential if terminated else phi_s[s2]
            shaped, delta, _ = shaping.shaped_td(R.scheme, r, R.gamma, False, phi_s[s], phi_next,
                                                 0.0, 0.0, 0.0, Q[o, a], v_next)
            if sums.shape[0] > 0:
                diagnostics.add(sums, ep, delta, v_o, diagnostics.softmax_entropy(Q, o, R.alpha, probs, v_o),
                                shaped - r)
            Q[o, a] += R.lr * delta
            if trace_o.size > 0:
                trace_o[k] = o
                trace_a[k] = a
                trace_dq[k] = R.lr * delta
                k += 1
            ret += r
            shaped_ret += shaped
            if terminated or t >= R.max_steps:
                break
            s = s2
        curve_env_return[ep] = ret
        curve_shaped_return[ep] = shaped_ret
        curve_length[ep] = t
        curve_reached[ep] = terminated
    return k


def _shapes(scheme: potentials.Scheme) -> bool:
    """The scheme shapes with its (state) potential: PBRS; under ``none`` the potential only sets Q0 + phi."""
    return schemes.spec(scheme.name).potential == "state"


def _state_potential(scheme: potentials.Scheme, env) -> potentials.Potential:
    """The PBRS potential of ``scheme``; for ``none`` (q_init=potential), the env's built-in one."""
    if scheme.potential is not None:
        return scheme.potential
    if env.state_potential is None:
        raise ConfigError(f"scheme.state_potential=None is not allowed: algo.q_init=potential needs a state "
                          f"potential and env={env.name} has none built in")
    return potentials.resolve(env.state_potential, "state", key="env.state_potential")


def _observation_table(env, env_spec, scheme: potentials.Scheme) -> tuple[np.ndarray, bool]:
    """(phi_PBRS per observation, whether the states that share an observation share their potential)."""
    return registry.observation_table(env, _state_potential(scheme, env), env_spec.tabular_model(env))


def check_q_init(cfg: Plain) -> None:
    """``ConfigError`` unless ``algo.q_init=potential`` has a state potential with one value per
    observation (on the aliased gridworld two states share one); part of soft-Q's validation."""
    if cfg.algo.q_init != "potential":
        return
    env_spec = registry.spec(cfg.env.name)
    env = env_spec.schema(**cfg.env)
    scheme = potentials.from_config(cfg.scheme, cfg.env.name)
    potential = _state_potential(scheme, env)
    if env_spec.tabular_model and env_spec.tabular_model(env) is not None and \
            not _observation_table(env, env_spec, scheme)[1]:
        raise ConfigError(f"scheme.potential={potential.path} differs between the aliased states: "
                          "Q0 + phi(obs) (algo.q_init=potential) needs one value per observation")


def observation_potential(env, scheme: potentials.Scheme, env_spec=None) -> np.ndarray:
    """phi_PBRS per observation, for Q0 + phi (``check_q_init`` made sure states sharing an
    observation share their potential)."""
    return _observation_table(env, env_spec or registry.spec(env.name), scheme)[0]


def train(env, scheme: potentials.Scheme | str, algo: SoftQConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, terminal_potential: float = 0.0,
          record: bool = False, evaluation: evaluation_.Plan | None = None) -> RunResult:
    """Train tabular soft Q-learning on a ``Run`` made from these objects. ``record`` keeps every
    update (obs, action, lr*delta) in ``params``; ``terminal_potential`` is phi(terminal) (Prop. 2's
    experiment shows what breaks without 0).

    Compiled when the env has a tabular model, the plain loop (``train_reference``) otherwise.
    ``scheme``: ``pbrs`` shapes with its potential; ``none`` does not shape (its potential, if
    given, is the phi of algo.q_init=potential; else the env's built-in one).
    """
    return _train(run_.of(env, scheme, algo, seed, episodes, evaluation), on_progress, terminal_potential, record)


def train_run(run: run_.Run, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """Train a ``Run`` (see ``train``)."""
    return _train(run, on_progress)


def greedy(run: run_.Run, result: RunResult) -> tuple[Callable, Callable]:
    """The deterministic policy of a finished run: the argmax of Q per observation (and the identity
    for the env's actions)."""
    return evaluation_.greedy_table_policy(result.params["Q"]), lambda a: a


def values(run: run_.Run, result: RunResult) -> np.ndarray:
    """The soft value alpha log sum_a exp(Q(o, a) / alpha) per observation."""
    from scipy.special import logsumexp

    return run.algo.alpha * logsumexp(result.params["Q"] / run.algo.alpha, axis=1)


def sampler(run: run_.Run, result: RunResult, rng: np.random.Generator) -> tuple[Callable, Callable]:
    """The Boltzmann policy softmax(Q / alpha) of a finished run, sampled with ``rng``."""
    probs = evaluation_.softmax_rows(result.params["Q"], run.algo.alpha)
    return evaluation_.sampled_table_policy(probs, rng), lambda a: a


class _Table:
    """Q[obs, a], from Q0 (0, or Q0 + phi(obs) for ``q_init=potential``): what the greedy policy, the
    saved policy and the driver read."""

    extra_columns = ()

    def acting(self, done: int) -> np.ndarray:
        return self.Q

    def params(self, done: int) -> dict:
        return {"Q": self.Q.copy()}

    def finish(self) -> dict:
        return {}

    def diagnostics(self, sums, curve):
        return diagnostics.means(sums, curve["length"])


class Compiled(_Table):
    """Soft-Q's compiled segment over the env's outcome model, fed ``default_rng(seed)``; ``record``
    keeps every update (obs, action, lr * delta)."""

    def __init__(self, run: run_.Run, model: tabular.OutcomeModel, terminal_potential: float = 0.0,
                 record: bool = False):
        env, scheme, algo = run.env, run.scheme, run.algo
        self.M = model.arrays
        self.phi_s, _ = registry.potential_tables(env, scheme.potential if _shapes(scheme) else None, model)
        self.Q = np.zeros((model.n_obs, model.n_actions))
        if algo.q_init == "potential":
            self.Q += observation_potential(env, scheme, run.env_spec)[:, None]
        steps = registry.time_limit(env)
        self.rule = Rule(shaping.scheme_id(scheme.name), float(algo.gamma), float(algo.alpha), float(algo.lr),
                         float(terminal_potential), int(steps))
        size = run.episodes * steps if record else 0
        self.record = record
        self.trace_o, self.trace_a, self.trace_dq = np.zeros(size, np.int64), np.zeros(size, np.int64), np.zeros(size)
        self.k = 0
        self.rng = np.random.default_rng(run.seed)

    def segment(self, first, count, curve, sums):
        self.k = segment(self.Q, self.rng, first, count, curve["env_return"], curve["shaped_return"], curve["length"],
                         curve["reached_goal"], self.M, self.phi_s, self.rule, self.trace_o, self.trace_a,
                         self.trace_dq, self.k, sums)

    def finish(self) -> dict:
        if not self.record:
            return {}
        return dict(trace_obs=self.trace_o[:self.k], trace_action=self.trace_a[:self.k], trace_dq=self.trace_dq[:self.k])


def _train(run: run_.Run, on_progress: Callable[[int], None] | None = None, terminal_potential: float = 0.0,
           record: bool = False) -> RunResult:
    model = run.env_spec.tabular_model(run.env) if run.env_spec.tabular_model else None
    if model is None:
        if record:  # only experiment=soft_q_equivalence records, and build.check requires a model for it
            raise ValueError(f"env={run.env.name}: recording soft-Q updates needs a compiled tabular model")
        return _reference(run, on_progress, terminal_potential)
    return driver.train(run, Compiled(run, model, terminal_potential, record), on_progress)


def train_reference(env, scheme: potentials.Scheme | str, algo: SoftQConfig, seed: int, episodes: int,
                    on_progress: Callable[[int], None] | None = None, terminal_potential: float = 0.0,
                    evaluation: evaluation_.Plan | None = None) -> RunResult:
    """``_reference`` of a ``Run`` made from these objects."""
    return _reference(run_.of(env, scheme, algo, seed, episodes, evaluation), on_progress, terminal_potential)


def _reference(run: run_.Run, on_progress: Callable[[int], None] | None = None,
               terminal_potential: float = 0.0) -> RunResult:
    """``Plain`` under the driver."""
    return driver.train(run, Plain(run, terminal_potential), on_progress)


class Plain(_Table):
    """Soft Q-learning as a plain loop over the env's ``gymnasium.make``: the oracle for the compiled
    loop and the trainer of finite envs without a tabular model. One Generator per run
    (``reset(seed=seed)``'s ``np_random``), drawn by env and agent in step order."""

    def __init__(self, run: run_.Run, terminal_potential: float = 0.0):
        env, scheme, algo = run.env, run.scheme, run.algo
        self.run, self.terminal_potential = run, terminal_potential
        self.pot = scheme.potential if _shapes(scheme) else None
        self.gym_env = run.env_spec.make(env)
        n_obs, n_actions = self.gym_env.observation_space.n, self.gym_env.action_space.n
        self.Q = np.zeros((n_obs, n_actions))
        self.obs, self.info = self.gym_env.reset(seed=run.seed)
        self.rng = self.gym_env.unwrapped.np_random
        if algo.q_init == "potential":
            init = _state_potential(scheme, env)
            self.Q += np.array([init(obs, {}) for obs in range(n_obs)])[:, None]  # phi per observation (info unknown)
        self.probs, self.spare = np.empty(n_actions), np.empty(n_actions)

    def segment(self, first, count, curve, sums):
        algo, pot, gym_env, rng, Q, probs, spare = (self.run.algo, self.pot, self.gym_env, self.rng, self.Q,
                                                    self.probs, self.spare)
        terminal_potential = self.terminal_potential
        boltzmann, sample, rule = boltzmann_row.py_func, sample_action.py_func, shaping.shaped_td.py_func
        add, entropy = diagnostics.add.py_func, diagnostics.softmax_entropy.py_func
        code = shaping.scheme_id(self.run.scheme.name)
        for ep in range(first, first + count):
            if ep:
                self.obs, self.info = gym_env.reset()
            o, info = self.obs, self.info
            ret, shaped_ret, t = 0.0, 0.0, 0
            phi = pot(o, info) if pot is not None else 0.0
            while True:
                v_o = boltzmann(Q, o, algo.alpha, probs)
                a = sample(probs, rng.random())
                o2, r, terminated, truncated, info = gym_env.step(a)
                t += 1
                v_next = 0.0 if terminated else boltzmann(Q, o2, algo.alpha, spare)
                phi_next = terminal_potential if terminated else (pot(o2, info) if pot is not None else 0.0)
                shaped, delta, _ = rule(code, float(r), algo.gamma, False, phi, phi_next, 0.0, 0.0, 0.0, Q[o, a],
                                        v_next)
                if sums.shape[0]:
                    add(sums, ep, delta, v_o, entropy(Q, o, algo.alpha, probs, v_o), shaped - r)
                Q[o, a] += algo.lr * delta
                ret += r
                shaped_ret += shaped
                if terminated or truncated:
                    break
                o, phi = o2, phi_next
            set_row(curve, ep, ret, shaped_ret, t, terminated)

    def finish(self) -> dict:
        self.gym_env.close()
        return {}


def equivalence(env, algo: SoftQConfig, seed: int, episodes: int,
                terminal_potential: float = 0.0, scheme: potentials.Scheme | str = "pbrs") -> dict:
    """Prop. 2 as an experiment: PBRS from Q0 vs no shaping from Q0 + phi, same seed (same stream).

    Returns the largest |Delta Q_k - Delta Q'_k| over every step k and entry (over the steps while
    both agents took the same actions), the largest |Q' - Q - phi| at the end, whether the action
    sequences agree, and the number of updates and terminal transitions compared.
    """
    pbrs = potentials.as_scheme(scheme, env)
    zero, init = replace(algo, q_init="zero"), replace(algo, q_init="potential")
    shaped = train(env, pbrs, zero, seed, episodes, terminal_potential=terminal_potential, record=True)
    unshaped = potentials.Scheme("none", pbrs.potential)  # its potential only initialises Q0 + phi
    plain = train(env, unshaped, init, seed, episodes, record=True)
    same = traces.compare(shaped, plain)
    phi_obs = observation_potential(env, unshaped)
    scale = float(np.abs(plain.params["Q"]).max())
    terminals = int(shaped.curve["reached_goal"].sum())
    gap_final = float(np.abs(plain.params["Q"] - shaped.params["Q"] - phi_obs[:, None]).max())
    return {
        "max_abs_delta_q_gap": same["max_abs_delta_q_gap"],
        "max_abs_q_gap_final": gap_final,
        "relative_q_gap_final": gap_final / scale,
        "actions_agree": same["actions_agree"],
        "steps_compared": same["steps_compared"],
        "first_disagreement": same["first_disagreement"],
        "terminal_transitions": terminals,
        "terminal_potential": terminal_potential,
    }


def equivalence_of(run: run_.Run) -> dict:
    """``experiment=soft_q_equivalence`` on a built ``Run``: ``equivalence`` of its env, learner, seed,
    episodes, terminal potential and scheme."""
    return equivalence(run.env, run.algo, run.seed, run.episodes, run.scheme.terminal_potential, run.scheme)
