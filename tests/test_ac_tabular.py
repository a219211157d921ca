"""Tabular AC-PBA: hand-computed updates, compiled loop == reference loop, determinism."""

import numpy as np
import pytest

from pba_bench import metrics, potentials
from pba_bench.trainers.ac_tabular import AcTabularConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.envs import puddle_jump as pj
from pba_bench.trainers import ac_tabular, diagnostics

UP, DOWN, LEFT, RIGHT, JUMP = range(5)
TRAINERS = [ac_tabular.train, ac_tabular.train_reference]


def _two_steps(trainer, scheme):
    # Seed 53 draws u = (0.011, 0.719, 0.331): a0 = up, a1 = right and, for look-ahead, the
    # drawn-but-not-executed a2 = down at the truncation. Trajectory (0,0) -> (0,1) -> (1,1).
    env = PuddleJumpConfig(max_episode_steps=2)
    algo = AcTabularConfig(lr_actor=0.2, lr_critic=0.001, gamma=0.9)
    kwargs = {"u0": 0.3, "u1": 0.5} | ({} if scheme == "pbrs" else {"advice_high": 0.6})
    return trainer(env, potentials.Scheme(scheme, potentials.for_scheme(scheme, env.name, None, kwargs)), algo, 53, 1)


def _theta_row(a, coef):
    """Expected theta row after one update from 0: lr*coef*(onehot(a) - 0.2)."""
    row = np.full(5, 0.2 * coef * -0.2)
    row[a] = 0.2 * coef * 0.8
    return row


# Potentials with u0=0.3, u1=0.5, L=0.6: closer actions 0.6, others (5*0.3 - 2*0.6)/3 = 0.1;
# phi(s) = 0.3 on rows 0-1. r = -0.05 each step; V starts at 0, so delta_2 sees V(s1) = 0.
EXPECTED = {  # scheme: ((delta1, target1), (delta2, target2), shaped F1 + F2)
    "none": ((-0.05, -0.05), (-0.05, -0.05), 0.0),
    "pbrs": ((-0.05 + 0.9 * 0.3 - 0.3,) * 2, (-0.05 + 0.9 * 0.3 - 0.3,) * 2, 2 * (0.9 * 0.3 - 0.3)),
    "ahead": ((-0.05 + 0.9 * 0.6 - 0.6, -0.05 + 0.9 * 0.6 - 0.6 + 0.6),
              (-0.05 + 0.9 * 0.1 - 0.6, -0.05 + 0.9 * 0.1 - 0.6 + 0.6),
              (0.9 * 0.6 - 0.6) + (0.9 * 0.1 - 0.6)),
    "back": ((-0.05 + 0.6,) * 2, (-0.05 + 0.6 - 0.6 / 0.9,) * 2, 0.6 + (0.6 - 0.6 / 0.9)),
}


@pytest.mark.parametrize("trainer", TRAINERS)
@pytest.mark.parametrize("scheme", list(EXPECTED))
def test_two_step_updates_by_hand(trainer, scheme):
    (d1, t1), (d2, t2), f_total = EXPECTED[scheme]
    result = _two_steps(trainer, scheme)
    theta, V = result.params["theta"], result.params["V"]
    assert theta[pj.state_index(0, 0)] == pytest.approx(_theta_row(UP, t1), rel=1e-12)
    assert theta[pj.state_index(0, 1)] == pytest.approx(_theta_row(RIGHT, t2), rel=1e-12)
    assert V[pj.state_index(0, 0)] == pytest.approx(0.001 * d1, rel=1e-12)
    assert V[pj.state_index(0, 1)] == pytest.approx(0.001 * d2, rel=1e-12)
    touched = np.zeros(100, bool)
    touched[[0, 10]] = True
    assert (theta[~touched] == 0).all() and (V[~touched] == 0).all()
    assert result.curve["env_return"][0] == pytest.approx(-0.1)
    assert result.curve["shaped_return"][0] == pytest.approx(-0.1 + f_total)
    assert result.curve["length"][0] == 2 and not result.curve["reached_goal"][0]


@pytest.mark.parametrize("alias", [True, False])
@pytest.mark.parametrize("scheme", ["none", "pbrs", "ahead", "back"])
def test_compiled_equals_reference(scheme, alias):
    env = PuddleJumpConfig(alias=alias, max_episode_steps=300)
    algo = AcTabularConfig()
    fast = ac_tabular.train(env, scheme, algo, 7, 25)
    ref = ac_tabular.train_reference(env, scheme, algo, 7, 25)
    assert fast.curve["reached_goal"].any() and not fast.curve["reached_goal"].all()  # both endings
    for key in fast.curve:
        assert np.array_equal(fast.curve[key], ref.curve[key]), key
    assert np.array_equal(fast.params["theta"], ref.params["theta"])
    assert np.array_equal(fast.params["V"], ref.params["V"])
    assert fast.diagnostics.keys() == ref.diagnostics.keys() == set(diagnostics.TABULAR)
    for key in fast.diagnostics:
        assert np.array_equal(fast.diagnostics[key], ref.diagnostics[key]), key


def test_same_seed_same_curve_and_different_seed_differs():
    env, algo = PuddleJumpConfig(), AcTabularConfig()
    a = ac_tabular.train(env, "back", algo, 1, 40)
    b = ac_tabular.train(env, "back", algo, 1, 40)
    c = ac_tabular.train(env, "back", algo, 2, 40)
    assert all(np.array_equal(a.curve[k], b.curve[k]) for k in a.curve)
    assert not np.array_equal(a.curve["env_return"], c.curve["env_return"])


def test_progress_chunks_do_not_change_the_result():
    env, algo = PuddleJumpConfig(), AcTabularConfig()
    seen = []
    chunked = ac_tabular.train(env, "ahead", algo, 4, 250, on_progress=seen.append)
    assert seen[-1] == 250 and len(seen) > 1 and seen == sorted(seen)
    ref = ac_tabular.train_reference(env, "ahead", algo, 4, 250)
    assert np.array_equal(chunked.curve["env_return"], ref.curve["env_return"])


def test_episodes_to_converge():
    r = np.array([0, 0, 10, 10, 0, 10, 10, 10, 10], float)
    assert metrics.episodes_to_converge_by_return(r, 2, 10) == 7  # mean of episodes 6-7 and on
    assert metrics.episodes_to_converge_by_return(r, 1, 10) == 6
    assert metrics.episodes_to_converge_by_return(r[:5], 2, 10) is None
    assert metrics.episodes_to_converge_by_return(np.full(3, 10.0), 2, 10) == 2
