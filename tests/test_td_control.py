"""Tabular Q-learning, SARSA and Expected SARSA with advice, DPBA and PIES (pba_bench.trainers.td_control):
update rules by hand, the compiled loop against the plain one, Wiewiora's equivalences exactly, what
breaks them, and the look-back fixed point on the known model. Every test over ``LEARNERS`` covers
every entry of the family in the registry."""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

from pba_bench import exact, potentials
from pba_bench.trainers.td_control import TdControlConfig
from pba_bench.envs import tabular
from pba_bench.envs.gym_env import GymConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.trainers import run as run_
from pba_bench.trainers import registry, td_control, td_equivalence, traces

EX = "pba_bench.examples.advice_grids"
TOY = GymConfig(id="pba_bench/AdviceToy-v0")
LEARNERS = tuple(name for name, spec in registry.ALGOS.items() if spec.schema is TdControlConfig)
EXPLORATIONS = ("epsilon_greedy", "boltzmann")


def advice_scheme(name: str, advice: str = "toy_good", **kw) -> potentials.Scheme:
    return potentials.Scheme(name, advice=potentials.resolve_advice(f"{EX}:{advice}"), **kw)


def toy_scheme(name: str) -> potentials.Scheme:
    """Any scheme on the toy, with its example potentials and advice."""
    if name in ("dpba", "pies"):
        return advice_scheme(name, advice_lr=0.3, xi_episodes=5)
    state, action = f"{EX}:toy_closer", f"{EX}:toy_good_potential"
    pot = None if name == "none" else potentials.resolve(state if name == "pbrs" else action, potentials.kind_of(name))
    return potentials.Scheme(name, pot, state_path=state, action_path=action)


class FixedDraws:
    """A generator stand-in returning given uniforms in order."""

    def __init__(self, *values):
        self.values = list(values)

    def random(self):
        return self.values.pop(0)


# --- the action choice -------------------------------------------------------------------------------

def test_epsilon_greedy_explores_below_epsilon_and_breaks_ties_uniformly():
    values = np.array([[1.0, 3.0, 3.0, 0.0]])
    probs = np.empty(4)
    choose = td_control.choose.py_func
    # u < epsilon: the random action floor(v * 4)
    assert choose(values, td_control.EPSILON_GREEDY, 0.5, 1.0, FixedDraws(0.2, 0.8), probs) == 3
    # u >= epsilon: the greedy actions are 1 and 2; v = 0.4 picks the first, v = 0.6 the second
    assert choose(values, td_control.EPSILON_GREEDY, 0.5, 1.0, FixedDraws(0.7, 0.4), probs) == 1
    assert choose(values, td_control.EPSILON_GREEDY, 0.5, 1.0, FixedDraws(0.7, 0.6), probs) == 2
    # the compiled one draws the same
    assert td_control.choose(values, td_control.EPSILON_GREEDY, 0.5, 1.0, np.random.default_rng(3), probs) == \
        choose(values, td_control.EPSILON_GREEDY, 0.5, 1.0, np.random.default_rng(3), probs)


def test_boltzmann_draws_from_the_softmax_of_values_over_temperature():
    values = np.array([[0.0, np.log(3.0)]])  # temperature 1: probabilities 1/4, 3/4
    probs = np.empty(2)
    assert td_control.choose.py_func(values, td_control.BOLTZMANN, 0.0, 1.0, FixedDraws(0.24), probs) == 0
    assert np.allclose(probs, [0.25, 0.75])
    assert td_control.choose.py_func(values, td_control.BOLTZMANN, 0.0, 1.0, FixedDraws(0.26), probs) == 1
    td_control.choose.py_func(values, td_control.BOLTZMANN, 0.0, 0.5, FixedDraws(0.5), probs)  # temperature 1/2
    assert np.allclose(probs, [0.1, 0.9])


def test_epsilon_of_episode_k_falls_linearly_and_xi_over_xi_episodes():
    run = run_.of(TOY, advice_scheme("pies", xi_episodes=4), TdControlConfig(epsilon=0.5, epsilon_final=0.1), 0, 10)
    rule = td_control.rule_of(run)
    rates = [td_control.episode_rates.py_func(rule, k) for k in (0, 2, 5, 10)]
    assert np.allclose(rates, [(0.5, 1.0), (0.42, 0.5), (0.3, 0.0), (0.1, 0.0)])


# --- one update by hand ------------------------------------------------------------------------------

def first_update(learner: str, scheme: str, seed: int = 4):
    """(trace of the first episode, the toy's first transition with every random number drawn by hand):
    epsilon = 1, so an action is floor(v * 4) of its second uniform."""
    algo = TdControlConfig(name=learner, lr=0.5, gamma=0.9, epsilon=1.0, epsilon_final=1.0)
    result = td_control.train_run(run_.of(TOY, toy_scheme(scheme), algo, seed, 1), record=True)
    draws = np.random.default_rng(seed).random(4)
    a0, a1 = int(draws[1] * 4), int(draws[3] * 4)  # the first action, then the next one drawn
    env = gym.make(TOY.id).unwrapped
    cell1, r, done = env.move((2, 1), a0)
    return result.params, 2, a0, env.index(cell1), a1, r, done


@pytest.mark.parametrize("learner", LEARNERS)
@pytest.mark.parametrize("scheme", ["none", "pbrs", "ahead", "back", "dpba", "pies"])
def test_first_update_by_hand(learner, scheme):
    params, o0, a0, o1, a1, r, done = first_update(learner, scheme)
    assert not done and r == 0.0  # the start is two steps from the goal
    lr, gamma, beta = 0.5, 0.9, 0.3
    steps = {0: 1, 1: 0, 2: 2, 3: 3}
    good = {(0, 1), (2, 0), (3, 3)}  # (obs, action) pairs whose move the good advice rewards
    phi = lambda o, a: float((o, a) in good)  # noqa: E731 - the toy's action potential, by hand
    # Q-learning bootstraps on the first argmax of Q (+ phi for look-ahead) at o1, all 0 but phi;
    # Expected SARSA on pi(.|o1), uniform at epsilon = 1 (Q(o1, .) = 0, so only F's phi term remains)
    b = a1 if learner == "sarsa" else (int(np.argmax([phi(o1, x) for x in range(4)])) if scheme == "ahead" else 0)
    expected_dphi = 0.0
    if scheme == "none":
        F = 0.0
    elif scheme == "pbrs":
        F = gamma * -steps[o1] - -steps[o0]
    elif scheme == "ahead" and learner == "expected_sarsa":
        F = gamma * sum(0.25 * phi(o1, x) for x in range(4)) - phi(o0, a0)
    elif scheme == "ahead":
        F = gamma * phi(o1, b) - phi(o0, a0)
    elif scheme == "back":
        F = phi(o0, a0)  # phi(s_-1, a_-1) = 0 at the first step
    elif scheme == "dpba":
        advised = float((o0, a0) in good)  # R'(s, a, s') of this transition
        expected_dphi = beta * (-advised + gamma * 0.0 - 0.0)
        F = gamma * (expected_dphi if (o1, a1) == (o0, a0) else 0.0) - 0.0
    else:  # pies: Q learns the env reward alone; Phi learns -R' (xi = 1 in the first episode)
        expected_dphi = beta * -float((o0, a0) in good)
        F = 0.0
    assert params["trace_obs"][0] == o0 and params["trace_action"][0] == a0
    assert params["trace_dq"][0] == pytest.approx(lr * (r + F), abs=1e-15)
    assert params["trace_dphi"][0] == pytest.approx(expected_dphi, abs=1e-15)


def test_expected_sarsas_pi_is_the_distribution_choose_draws_from():
    """pi(.|s') by hand: epsilon-greedy puts epsilon / n on every action and (1 - epsilon) / m more on
    each of the m greedy ones (ties within TIE_RTOL); Boltzmann is softmax(values / temperature); and
    ``choose``'s empirical frequencies match it."""
    values = np.array([[1.0, 3.0, 3.0 - 1e-12, 0.0]])  # a 1e-12 gap counts as a tie
    probs = np.empty(4)
    td_control.behaviour_probs.py_func(values, td_control.EPSILON_GREEDY, 0.2, 1.0, probs)
    assert np.allclose(probs, [0.05, 0.45, 0.45, 0.05], rtol=0, atol=1e-15)
    td_control.behaviour_probs.py_func(values, td_control.BOLTZMANN, 0.2, 0.5, probs)
    assert np.allclose(probs, np.exp(values[0] / 0.5) / np.exp(values[0] / 0.5).sum())
    rng, spare = np.random.default_rng(0), np.empty(4)
    draws = [td_control.choose.py_func(values, td_control.EPSILON_GREEDY, 0.2, 1.0, rng, spare) for _ in range(20000)]
    assert np.allclose(np.bincount(draws, minlength=4) / 20000, [0.05, 0.45, 0.45, 0.05], atol=0.01)
    Q = np.array([[2.0, -1.0, 4.0, 0.5]])
    assert td_control.expected_value.py_func(np.array([0.1, 0.2, 0.3, 0.4]), Q, 0) == pytest.approx(1.4, abs=1e-15)
    assert td_control.expected_value(np.array([0.1, 0.2, 0.3, 0.4]), Q, 0) == td_control.expected_value.py_func(
        np.array([0.1, 0.2, 0.3, 0.4]), Q, 0)


def test_expected_sarsas_second_update_by_hand():
    """One update with a non-zero Q(s', .) and epsilon < 1: Expected SARSA's target is
    r + gamma * sum_b pi(b|s') Q(s', b), pi the epsilon-greedy behaviour at s' before the update; SARSA's
    is r + gamma * Q(s', a'), Q-learning's r + gamma * max_b Q(s', b). The toy's transitions are
    deterministic and Q0 = phi(s, a) (``q_init=action_potential``) makes Q(s', .) differ by action."""
    pot = potentials.resolve(f"{EX}:toy_good_potential", "action")
    phi = np.array([[pot(o, {}, a) for a in range(4)] for o in range(4)])
    eps, lr, gamma = 0.4, 0.5, 0.9
    firsts = {}
    for learner in LEARNERS:
        algo = TdControlConfig(name=learner, lr=lr, gamma=gamma, epsilon=eps, epsilon_final=eps,
                               q_init="action_potential")
        scheme = potentials.Scheme("none", state_path=None, action_path=f"{EX}:toy_good_potential")
        result = td_control.train_run(run_.of(TOY, scheme, algo, 4, 1), record=True)
        firsts[learner] = result.params
    env = gym.make(TOY.id).unwrapped
    p = firsts["expected_sarsa"]
    o0, a0 = int(p["trace_obs"][0]), int(p["trace_action"][0])
    cell1, r, done = env.move((2, 1), a0)
    o1 = env.index(cell1)
    assert not done
    row = phi[o1]
    greedy = np.isclose(row, row.max())
    pi = eps / 4 + (1 - eps) * greedy / greedy.sum()
    assert p["trace_dq"][0] == pytest.approx(lr * (r + gamma * (pi @ row) - phi[o0, a0]), abs=1e-15)
    q = firsts["q_learning"]
    assert q["trace_obs"][0] == o0 and q["trace_action"][0] == a0  # the same first draws
    assert q["trace_dq"][0] == pytest.approx(lr * (r + gamma * row.max() - phi[o0, a0]), abs=1e-15)
    if (pi @ row) != row.max():
        assert p["trace_dq"][0] != q["trace_dq"][0]


def test_terminal_step_bootstraps_nothing_and_dpba_takes_phi_terminal_zero():
    """From (1,1), right reaches the goal: target r + F with Q(goal) = Phi(goal) = 0."""
    for seed in range(40):
        algo = TdControlConfig(name="sarsa", lr=0.5, gamma=0.9, epsilon=1.0, epsilon_final=1.0)
        result = td_control.train_run(run_.of(TOY, advice_scheme("dpba", advice_lr=0.3), algo, seed, 1), record=True)
        p = result.params
        if len(p["trace_obs"]) == 2 and p["trace_obs"][1] == 0:  # up, then right into the goal
            assert p["trace_dphi"][1] == pytest.approx(0.3 * -1.0)  # R' = 1 on (1,1) -> goal, Phi(goal) = 0
            # F = gamma * 0 - Phi_t(s, a) = 0 (Phi(1,1, right) was 0); r = 1; Q(goal) = 0
            assert p["trace_dq"][1] == pytest.approx(0.5 * 1.0)
            return
    pytest.fail("no seed took up then right")


# --- compiled loop = plain loop ---------------------------------------------------------------------

ENVS = {
    "gridworld": PuddleJumpConfig(),
    "gridworld_unaliased": PuddleJumpConfig(alias=False),
    "frozen_lake": GymConfig(id="FrozenLake-v1", kwargs={"map_name": "8x8"},
                             state_potential="pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8",
                             action_potential="pba_bench.suite.frozen_lake_8x8:toward_goal"),
    "cliff": GymConfig(id="CliffWalking-v1", max_episode_steps=100),
    "taxi": GymConfig(id="Taxi-v4", max_episode_steps=60),
    "toy": TOY,
}


def scheme_on(env_key: str, name: str) -> potentials.Scheme:
    env = ENVS[env_key]
    if name in ("dpba", "pies"):
        return advice_scheme(name, "toy_bad" if env_key == "toy" else "grid_good", advice_lr=0.2, xi_episodes=7,
                             acts_on="q_plus_phi" if env_key == "toy" else "q")
    if env_key == "toy":
        return toy_scheme(name)
    if env_key in ("cliff", "taxi"):
        pot = {"pbrs": "pba_bench.examples.corridor:closer", "ahead": "pba_bench.examples.corridor:go_right",
               "back": "pba_bench.examples.corridor:go_right"}.get(name)
        return potentials.Scheme(name, pot and potentials.resolve(pot, potentials.kind_of(name)))
    return potentials.as_scheme(name, env)


@pytest.mark.parametrize("env_key", list(ENVS))
@pytest.mark.parametrize("learner", LEARNERS)
@pytest.mark.parametrize("scheme", ["none", "pbrs", "ahead", "back", "dpba", "pies"])
def test_compiled_loop_equals_the_plain_loop(env_key, learner, scheme):
    env = ENVS[env_key]
    for exploration in EXPLORATIONS:
        algo = TdControlConfig(name=learner, exploration=exploration, epsilon=0.3, epsilon_final=0.05, lr=0.3)
        run = run_.of(env, scheme_on(env_key, scheme), algo, 7, 12)
        fast, plain = td_control.train_run(run), td_control.reference_run(run)
        for column in fast.curve:
            assert np.array_equal(fast.curve[column], plain.curve[column]), (exploration, column)
        assert np.array_equal(fast.params["Q"], plain.params["Q"])
        for column in fast.diagnostics:  # the same sums in the same order: equal to the bit
            assert np.array_equal(fast.diagnostics[column], plain.diagnostics[column]), (exploration, column)
        assert set(fast.diagnostics) == set(plain.diagnostics) and np.isfinite(fast.diagnostics["entropy"]).all()
        if scheme in ("dpba", "pies"):
            assert np.array_equal(fast.params["Phi"], plain.params["Phi"])


def test_a_users_finite_env_trains_through_the_plain_loop():
    env = GymConfig(id="pba_bench.examples.corridor:Corridor-v0", max_episode_steps=50)
    scheme = potentials.Scheme("ahead", potentials.resolve("pba_bench.examples.corridor:go_right", "action"))
    run = run_.of(env, scheme, TdControlConfig(name="sarsa"), 0, 20)
    assert run.env_spec.tabular_model(env) is None
    result = td_control.train_run(run)
    assert result.curve["reached_goal"][-5:].all()
    assert np.array_equal(result.curve["length"], td_control.reference_run(run).curve["length"])


def test_the_advice_envs_outcome_models_replay_the_envs():
    for env_id in ("pba_bench/AdviceToy-v0", "pba_bench/AdviceGrid-v0"):
        env = gym.make(env_id)
        model = tabular.model_of(env)
        rng = np.random.default_rng(0)
        for _ in range(20):
            obs, _ = env.reset()
            assert obs == model.obs_of[model.start_state]
            s = model.start_state
            for _ in range(50):
                a = int(rng.integers(4))
                obs, r, term, _, _ = env.step(a)
                assert (obs, r, term) == (model.next_state[s, a, 0], model.reward[s, a, 0], model.terminated[s, a, 0])
                s = obs
                if term:
                    break


# --- Wiewiora's equivalences --------------------------------------------------------------------------

@pytest.mark.parametrize("learner", LEARNERS)
@pytest.mark.parametrize("exploration", EXPLORATIONS)
@pytest.mark.parametrize("env_key", ["gridworld_unaliased", "frozen_lake"])
def test_shaped_learner_equals_the_unshaped_one_from_q0_plus_phi(learner, exploration, env_key):
    """(a) PBRS from Q0 = unshaped from Q0 + Phi(s); (b) look-ahead acting on Q + phi = no advice from
    Q0 + phi(s, a): the same actions under the same random numbers, Q' = Q + Phi after every update."""
    algo = TdControlConfig(name=learner, exploration=exploration, epsilon=0.3)
    out = td_equivalence.equivalence(run_.of(ENVS[env_key], "none", algo, 5, 150))
    for name in ("pbrs", "ahead"):
        pair = out[name]
        assert pair["actions_agree"], (name, pair)
        assert pair["max_abs_delta_q_gap"] < 1e-9 and pair["max_abs_q_gap_final"] < 1e-9, (name, pair)
        assert pair["terminal_transitions"] > 0  # Phi(terminal) = 0 was exercised


def test_a_pair_that_is_not_equivalent_is_told_apart():
    """The comparison can fail: look-back from Q0 against no advice from Q0 + phi(s, a) disagree at once."""
    run = run_.of(ENVS["gridworld_unaliased"], "none", TdControlConfig(name="sarsa"), 5, 50)
    shaped, plain = td_equivalence.pair(run, "ahead")
    back = replace(shaped, scheme=replace(shaped.scheme, name="back"))
    out = traces.compare(td_control.train_run(back, record=True), td_control.train_run(plain, record=True))
    assert not out["actions_agree"] or out["first_gap_step"] is not None


def test_a_learned_potential_breaks_the_look_ahead_equivalence_at_its_first_change():
    """(c) DPBA (corrected) is look-ahead advice with a potential that changes as it learns: equal to
    SARSA from Q0 = Phi0 = 0 until the first update that changes Phi, different from that step on."""
    algo = TdControlConfig(name="sarsa", epsilon=0.2)
    dynamic = td_control.train_run(run_.of(TOY, advice_scheme("dpba", acts_on="q_plus_phi", advice_lr=0.3), algo, 3, 30),
                                   record=True)
    plain = td_control.train_run(run_.of(TOY, "none", algo, 3, 30), record=True)
    out = traces.compare(dynamic, plain)
    first_change = int(np.flatnonzero(dynamic.params["trace_dphi"] != 0)[0])
    assert out["first_gap_step"] == first_change
    assert out["steps_compared"] > first_change and not out["actions_agree"]
    # with an advice reward that is always 0, Phi stays 0 and the two agree to the bit
    zero = potentials.Potential("zero", "advice", lambda obs, action, next_obs: 0.0, key="")
    silent = potentials.Scheme("dpba", advice=potentials.AdviceReward(zero), acts_on="q_plus_phi")
    calm = traces.compare(td_control.train_run(run_.of(TOY, silent, algo, 3, 30), record=True), plain)
    assert calm["actions_agree"] and calm["max_abs_delta_q_gap"] == 0.0


def test_cli_pairs_write_the_same_returns_and_lengths(tmp_path):
    from pba_bench import files, runner
    from composing import compose

    columns = {}
    for learner in LEARNERS:
        for tag, overrides in {"pbrs": ["scheme=pbrs"], "potential": ["scheme=none", "algo.q_init=potential"],
                               "ahead": ["scheme=ahead"], "action_potential": ["scheme=none",
                                                                               "algo.q_init=action_potential"]}.items():
            cfg = compose([f"algo={learner}", "env.alias=false", "seed=5", "episodes=80", *overrides])
            runner.run(cfg, tmp_path / f"{learner}_{tag}")
            curve = files.read_curve(tmp_path / f"{learner}_{tag}")
            columns[learner, tag] = (curve["env_return"].tolist(), curve["length"].tolist())
        assert columns[learner, "pbrs"] == columns[learner, "potential"]
        assert columns[learner, "ahead"] == columns[learner, "action_potential"]
        assert columns[learner, "pbrs"] != columns[learner, "ahead"]


# --- look-back on the known model ---------------------------------------------------------------------

def test_lookback_fixed_point_is_not_q_pi_shifted_by_a_function_of_s_and_sarsa_finds_it():
    """(d) Under a fixed behaviour policy (uniform: epsilon = 1), SARSA with look-back advice converges
    to Q = R + phi - f(s)/gamma + gamma P pi Q, f(s) = E[phi(s_-1, a_-1) | s]: on the toy that is not
    Q_pi plus a function of s alone, nor the telescoping guess Q_pi - f/gamma."""
    env = gym.make(TOY.id)
    model = tabular.exact_model(tabular.model_of(env))
    pot = potentials.resolve(f"{EX}:toy_good_potential", "action")
    phi = np.array([[pot(o, {}, a) for a in range(4)] for o in range(4)])
    fp = exact.lookback_q_fixed_point(model, np.full((4, 4), 0.25), phi, 0.3)
    live = [0, 2, 3]
    assert fp.spread[live].max() > 0.5  # the counterexample: Q - Q_pi differs across actions
    algo = TdControlConfig(name="sarsa", lr=0.002, gamma=0.3, epsilon=1.0, epsilon_final=1.0)
    Q = np.mean([td_control.train_run(run_.of(TOY, potentials.Scheme("back", pot), algo, seed, 20000)).params["Q"]
                 for seed in range(5)], axis=0)
    assert np.abs(Q - fp.Q)[live].max() < 0.1
    assert np.abs(Q - fp.guess)[live].max() > 0.5
