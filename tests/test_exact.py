"""The paper's theory on the exact gridworld model (no sampling): Props. 1-3 and the gradient claims."""

from dataclasses import replace

import numpy as np
import pytest

from pba_bench import exact
from pba_bench.envs import puddle_jump as pj
from pba_bench.errors import SingularPolicyError


def random_policy(rng, scale=0.5):
    return exact.softmax(rng.normal(size=(100, 5)) * scale)


def random_potential(rng, shape):
    phi = rng.normal(size=shape)
    phi[pj.GOAL_STATE] = 0.0
    return phi


@pytest.mark.parametrize("alias", [True, False])
@pytest.mark.parametrize("gamma", [1.0, 0.9])
def test_prop1_pbrs_shifts_every_policy_by_phi_s0(alias, gamma):
    rng = np.random.default_rng(1)
    model = pj.exact_model(0.3, alias)
    phi = random_potential(rng, 100)
    for _ in range(5):
        pi = random_policy(rng)
        plain = exact.evaluate(model, pi, gamma).J
        shaped = exact.evaluate(model, pi, gamma, reward=exact.pbrs_reward(model, phi, gamma)).J
        assert shaped == pytest.approx(plain - phi[model.start], abs=1e-9)


def test_prop1_optimal_policy_unchanged_by_pbrs():
    rng = np.random.default_rng(2)
    model = pj.exact_model(0.2, alias=True)
    phi = random_potential(rng, 100)
    shaped_model = replace(model, R=exact.pbrs_reward(model, phi, 1.0))
    plain, shaped = exact.best_memoryless_policy(model), exact.best_memoryless_policy(shaped_model)
    assert np.array_equal(plain.pi, shaped.pi)
    assert shaped.j_star_mdp == pytest.approx(plain.j_star_mdp - phi[model.start], abs=1e-9)
    assert shaped.evaluation.J == pytest.approx(plain.evaluation.J - phi[model.start], abs=1e-9)


def test_lookahead_identity_q_m_equals_q_m_shaped_plus_phi():
    rng = np.random.default_rng(3)
    for alias, gamma in [(True, 1.0), (False, 0.95)]:
        model = pj.exact_model(0.4, alias)
        phi = random_potential(rng, (100, 5))
        pi = random_policy(rng)
        q_m = exact.evaluate(model, pi, gamma).Q
        q_shaped = exact.evaluate(model, pi, gamma, reward=exact.lookahead_reward(model, pi, phi, gamma)).Q
        reached = np.isfinite(q_m).all(axis=1) & (np.arange(100) != pj.GOAL_STATE)
        assert reached.sum() == 89  # all but the goal and the puddle row, which nothing enters
        assert np.allclose(q_m[reached], (q_shaped + phi)[reached], rtol=0, atol=1e-8)


def test_best_memoryless_policy_is_deterministic_at_p_jump_0_2():
    """The paper says aliasing makes every optimal policy stochastic; on the exact model it does not."""
    model = pj.exact_model(0.2, alias=True)
    best = exact.best_memoryless_policy(model)
    assert best.evaluation.J == pytest.approx(998.95, abs=1e-9) == best.j_star_mdp
    assert set(np.unique(best.pi)) == {0.0, 1.0}
    aliased_obs = pj.state_index(9, 8)
    assert best.pi[aliased_obs].tolist() == [1.0, 0.0, 0.0, 0.0, 0.0]  # up, routed through (9,8)
    assert best.evaluation.visits[pj.state_index(8, 9)] == 0.0
    assert best.evaluation.visits[pj.state_index(9, 8)] == pytest.approx(1.0)
    assert best.evaluation.expected_length == pytest.approx(21.0)


def test_any_mix_at_the_aliased_observation_is_worse():
    model = pj.exact_model(0.2, alias=True)
    best = exact.best_memoryless_policy(model)
    for q_up in (0.99, 0.9, 0.5):
        pi = best.pi.copy()
        pi[pj.state_index(9, 8)] = [q_up, 0, 0, 1 - q_up, 0]
        assert exact.evaluate(model, pi).J < best.evaluation.J - 1e-6


def test_singular_evaluation_is_a_clear_error():
    with pytest.raises(SingularPolicyError, match="never reaches the goal"):
        exact.evaluate(pj.exact_model(0.0), np.full((100, 5), 0.2))
    with pytest.raises(SingularPolicyError, match="unreachable"):
        exact.best_memoryless_policy(pj.exact_model(0.0))


@pytest.fixture(scope="module")
def gradient_case():
    model = pj.exact_model(0.5, alias=False)
    theta = np.random.default_rng(0).normal(size=(100, 5)) * 0.5
    phi_s, phi_sa = pj.paper_potential_tables()
    return model, theta, phi_s, phi_sa, exact.finite_difference_gradient(model, theta, 1.0)


@pytest.mark.parametrize("scheme, add_back", [("none", False), ("pbrs", False), ("ahead", True)])
def test_expected_actor_update_is_the_true_gradient(gradient_case, scheme, add_back):
    model, theta, phi_s, phi_sa, grad = gradient_case
    update = exact.expected_actor_update(model, theta, scheme, phi_s, phi_sa, 1.0, add_back)
    assert np.abs(update - grad).max() < 1e-5 * np.abs(grad).max()


def test_lookahead_without_add_back_is_biased(gradient_case):
    model, theta, phi_s, phi_sa, grad = gradient_case
    update = exact.expected_actor_update(model, theta, "ahead", phi_s, phi_sa, 1.0, add_back=False)
    assert np.abs(update - grad).max() > 0.1 * np.abs(grad).max()


def test_prop3_lookback_add_back_changes_nothing(gradient_case):
    model, theta, phi_s, phi_sa, _ = gradient_case
    with_add_back = exact.expected_actor_update(model, theta, "back", phi_s, phi_sa, 1.0, add_back=True)
    without = exact.expected_actor_update(model, theta, "back", phi_s, phi_sa, 1.0, add_back=False)
    assert np.abs(with_add_back - without).max() < 1e-10


def test_lookback_is_not_the_true_gradient_and_the_gap_is_derived(gradient_case):
    """Look-back AC-PBA's mean actor step differs from grad J_M by exactly

        gap = sum_s d(s) grad f(s) + grad E[phi(s_T-1, a_T-1)],   f(s) = E[phi(s_-1, a_-1) | s_t = s].

    Its shaped reward depends on the previous step, so the state-only critic's fixed point holds
    -f(s)/gamma, which moves with the policy, while the actor's update treats it as a baseline;
    and the potential of the last action before termination is never cancelled. With the paper's
    potentials the goal is only entered by a "closer" move (phi = L always), so the second term
    vanishes and the gap is all the first: 0.9228 (max |.|) against max |grad J| = 5.695.
    """
    model, theta, phi_s, phi_sa, grad = gradient_case
    update = exact.expected_actor_update(model, theta, "back", phi_s, phi_sa, 1.0, add_back=False)
    gap = update - grad
    assert np.abs(gap).max() == pytest.approx(0.92281, rel=1e-4)
    assert np.abs(grad).max() == pytest.approx(5.69536, rel=1e-4)
    critic_term, last_step_term = exact.lookback_gap_terms(model, theta, phi_sa)
    assert np.abs(last_step_term).max() < 1e-8
    assert np.abs(gap - critic_term - last_step_term).max() < 1e-5


def test_lookback_gap_with_a_random_potential_has_both_terms(gradient_case):
    model, theta, phi_s, _, grad = gradient_case
    phi_sa = random_potential(np.random.default_rng(5), (100, 5))
    gap = exact.expected_actor_update(model, theta, "back", phi_s, phi_sa, 1.0, add_back=False) - grad
    critic_term, last_step_term = exact.lookback_gap_terms(model, theta, phi_sa)
    assert np.abs(last_step_term).max() > 0.01
    assert np.abs(gap - critic_term - last_step_term).max() < 1e-5
