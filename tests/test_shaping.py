"""The paper's potentials and the one advice rule, against hand-computed values."""

import numpy as np
import pytest

from pba_bench import potentials, shaping
from pba_bench.envs import puddle_jump as pj

UP, DOWN, LEFT, RIGHT, JUMP = range(5)
rule = shaping.shaped_td.py_func


def tables(**kwargs):
    """The paper's gridworld potentials (optionally with other parameters) as state tables."""
    pbrs = potentials.for_scheme("pbrs", "puddle_jump", None, {k: v for k, v in kwargs.items() if k != "advice_high"})
    pba = potentials.for_scheme("back", "puddle_jump", None, kwargs)
    return pj.potential_tables(pbrs, True)[0], pj.potential_tables(pba, True)[1]


def test_pbrs_potential_rows():
    phi_s, _ = tables()
    assert phi_s[pj.state_index(3, 0)] == 0.0 and phi_s[pj.state_index(3, 1)] == 0.0
    assert phi_s[pj.state_index(3, 3)] == 0.1 and phi_s[pj.state_index(0, 9)] == 0.1
    assert phi_s[pj.GOAL_STATE] == 0.0


def test_pba_potential_cells():
    _, phi = tables()
    at = lambda x, y: phi[pj.state_index(x, y)]  # noqa: E731
    # (0,0): up and right are closer; down, left (edges) and jump (no-op) are not: rest = -0.3/3.
    assert at(0, 0) == pytest.approx([0.15, -0.1, -0.1, 0.15, -0.1])
    # (4,1): up is blocked by the puddle; right and the jump (the way across) are closer.
    assert at(4, 1) == pytest.approx([-0.1, -0.1, -0.1, 0.15, 0.15])
    # (4,3): up, right closer; the jump back to row 1 is farther: rest = (0.5 - 0.3)/3.
    assert at(4, 3) == pytest.approx([0.15, 1 / 15, 1 / 15, 0.15, 1 / 15])
    # (9,5): only up is closer: rest = (0.5 - 0.15)/4.
    assert at(9, 5) == pytest.approx([0.15, 0.0875, 0.0875, 0.0875, 0.0875])
    assert (phi[pj.GOAL_STATE] == 0).all()


def test_pba_mean_over_actions_is_pbrs_potential():
    phi_s, phi_sa = tables(u0=0.2, u1=0.7, advice_high=1.3)
    live = np.arange(100) != pj.GOAL_STATE
    assert np.allclose(phi_sa.mean(axis=1)[live], phi_s[live])


# args: scheme, r, gamma, terminated, phi_s, phi_next, phi_sa, phi_next_sa, phi_prev_sa, v_s, v_next
def test_rule_none():
    assert rule(shaping.NONE, -0.05, 0.9, False, 9, 9, 9, 9, 9, 1.0, 2.0) == pytest.approx((-0.05, 0.75, 0.75))


def test_rule_pbrs():
    shaped, delta, target = rule(shaping.PBRS, 1.0, 0.5, False, 0.4, 0.2, 9, 9, 9, 0.1, 0.3)
    assert shaped == pytest.approx(1.0 + 0.5 * 0.2 - 0.4)
    assert delta == pytest.approx(shaped + 0.5 * 0.3 - 0.1) and target == delta


def test_rule_ahead_adds_phi_sa_back():
    shaped, delta, target = rule(shaping.AHEAD, 1.0, 0.5, False, 9, 9, 0.4, 0.2, 9, 0.1, 0.3)
    assert shaped == pytest.approx(1.0 + 0.5 * 0.2 - 0.4)
    assert delta == pytest.approx(shaped + 0.15 - 0.1)
    assert target == pytest.approx(delta + 0.4)


def test_rule_back_divides_previous_by_gamma():
    shaped, delta, target = rule(shaping.BACK, 1.0, 0.5, False, 9, 9, 0.4, 9, 0.2, 0.1, 0.3)
    assert shaped == pytest.approx(1.0 + 0.4 - 0.2 / 0.5)
    assert delta == pytest.approx(shaped + 0.15 - 0.1) and target == delta


def test_rule_terminal_zeroes_next_terms():
    for scheme in range(4):
        a = rule(scheme, 1.0, 0.5, True, 0.4, 123.0, 0.3, 456.0, 0.2, 0.1, 789.0)
        b = rule(scheme, 1.0, 0.5, True, 0.4, 0.0, 0.3, 0.0, 0.2, 0.1, 0.0)
        assert a == b
    assert rule(shaping.PBRS, 1.0, 0.5, True, 0.4, 7, 0, 0, 0, 0.1, 7)[1] == pytest.approx(1.0 - 0.4 - 0.1)


def test_compiled_rule_equals_python_rule():
    args = (1.0, 0.9, False, 0.4, 0.2, 0.3, 0.25, 0.1, 0.05, 0.6)
    for scheme in range(4):
        assert shaping.shaped_td(scheme, *args) == rule(scheme, *args)
