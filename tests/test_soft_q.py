"""Soft Q-learning: a hand-computed update, boundedness, and Prop. 2 exactly."""

import math

import numpy as np
import pytest

from pba_bench import potentials
from pba_bench.trainers.soft_q import SoftQConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.envs import puddle_jump as pj
from pba_bench.trainers import soft_q

UP = 0


def one_step(scheme, q_init, alpha=0.5):
    # Seed 53 first draws u = 0.011: a0 = up under the uniform initial policy, (0,0) -> (0,1).
    env = PuddleJumpConfig(max_episode_steps=1)
    algo = SoftQConfig(alpha=alpha, gamma=0.99, lr=0.1, q_init=q_init)
    phi = potentials.for_scheme("pbrs", env.name, None, {"u0": 0.3, "u1": 0.5})
    return soft_q.train(env, potentials.Scheme(scheme, phi), algo, 53, 1).params["Q"]


def test_first_update_by_hand_pbrs_from_zero():
    Q = one_step("pbrs", "zero")
    v_next = 0.5 * math.log(5)  # alpha * log sum exp(0)
    delta = -0.05 + (0.99 * 0.3 - 0.3) + 0.99 * v_next - 0.0
    assert Q[0, UP] == pytest.approx(0.1 * delta, rel=1e-12)
    assert np.count_nonzero(Q) == 1


def test_first_update_by_hand_plain_from_potential():
    Q = one_step("none", "potential")
    v_next = 0.3 + 0.5 * math.log(5)  # Q0(o') = phi = 0.3 for all actions
    delta = -0.05 + 0.99 * v_next - 0.3
    assert Q[0, UP] == pytest.approx(0.3 + 0.1 * delta, rel=1e-12)
    assert Q[pj.state_index(5, 5), 2] == 0.5  # untouched entries keep Q0 + phi (u1 beyond the puddle)


def test_q_stays_bounded():
    env, algo = PuddleJumpConfig(), SoftQConfig()
    result = soft_q.train(env, "pbrs", algo, 0, 600)
    bound = (1000 + algo.alpha * math.log(5) + 2 * 0.1) / (1 - algo.gamma)
    assert np.isfinite(result.params["Q"]).all()
    assert np.abs(result.params["Q"]).max() < bound


@pytest.mark.parametrize("alias", [True, False])
def test_prop2_shaped_and_initialised_agents_learn_identically(alias):
    env = PuddleJumpConfig(p_jump=0.5, alias=alias, max_episode_steps=2000)
    out = soft_q.equivalence(env, SoftQConfig(), seed=4, episodes=20)
    assert out["actions_agree"] and out["steps_compared"] >= 10_000 and out["terminal_transitions"] >= 1
    assert out["max_abs_delta_q_gap"] < 1e-9
    assert out["relative_q_gap_final"] < 1e-12


def test_prop2_breaks_without_zero_terminal_potential():
    env = PuddleJumpConfig(p_jump=0.5, max_episode_steps=2000)
    algo = SoftQConfig()
    out = soft_q.equivalence(env, algo, seed=4, episodes=20, terminal_potential=1.0)
    assert out["terminal_transitions"] >= 1
    assert out["max_abs_delta_q_gap"] >= algo.lr * algo.gamma * 1.0 - 1e-12  # the first terminal update
