"""The puddle-jump env against the paper's spec, cell by cell, with hand-written expectations."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from pba_bench.envs import puddle_jump as pj

UP, DOWN, LEFT, RIGHT, JUMP = range(5)


def spec_next(x, y, a):
    """The spec, written out independently of the env's tables: (cell on success, is random)."""
    if a == JUMP:
        return {1: ((x, 3), True), 3: ((x, 1), True)}.get(y, ((x, y), False))
    nx, ny = {UP: (x, y + 1), DOWN: (x, y - 1), LEFT: (x - 1, y), RIGHT: (x + 1, y)}[a]
    if nx < 0 or nx > 9 or ny < 0 or ny > 9 or ny == 2:
        return (x, y), False
    return (nx, ny), False


def make(p_jump=0.2, alias=True, seed=0):
    env = pj.PuddleJumpEnv(p_jump=p_jump, alias=alias)
    env.reset(seed=seed)
    return env


@pytest.mark.parametrize("a", range(5))
def test_every_cell_and_action_matches_spec_with_certain_jumps(a):
    for p_jump in (0.0, 1.0):
        env = make(p_jump=p_jump)
        for y in range(10):
            for x in range(10):
                if y == 2 or (x, y) == (9, 9):
                    continue
                env.reset(options={"state": (x, y)})
                _, reward, terminated, truncated, info = env.step(a)
                dest, is_random = spec_next(x, y, a)
                expected = dest if (not is_random or p_jump == 1.0) else (x, y)
                assert info["state"] == expected, ((x, y), a, p_jump)
                assert terminated == (expected == (9, 9)) and not truncated
                assert reward == pytest.approx(999.95 if expected == (9, 9) else -0.05)


def test_named_cases():
    env = make(p_jump=1.0)
    cases = [((0, 0), DOWN, (0, 0)), ((0, 0), LEFT, (0, 0)), ((9, 5), RIGHT, (9, 5)),
             ((4, 9), UP, (4, 9)), ((4, 1), UP, (4, 1)), ((4, 3), DOWN, (4, 3)),
             ((4, 1), JUMP, (4, 3)), ((4, 3), JUMP, (4, 1)), ((4, 5), JUMP, (4, 5)),
             ((4, 0), JUMP, (4, 0)), ((8, 9), RIGHT, (9, 9)), ((9, 8), UP, (9, 9))]
    for start, a, end in cases:
        env.reset(options={"state": start})
        assert env.step(a)[4]["state"] == end, (start, a)


def test_jump_succeeds_with_probability_p_jump():
    env = make(p_jump=0.3, seed=123)
    hits = 0
    for _ in range(20000):
        env.reset(options={"state": (5, 1)})
        hits += env.step(JUMP)[4]["state"] == (5, 3)
    assert abs(hits / 20000 - 0.3) < 0.015  # ~4.6 standard errors


def test_goal_step_reward_and_observations():
    env = make(alias=True)
    obs, info = env.reset()
    assert obs == 0 and info["state"] == (0, 0)
    obs, _, _, _, _ = env.reset(options={"state": (8, 9)})[0], 0, 0, 0, 0
    assert obs == 89  # (8,9) is observed as (9,8) = 10*8 + 9
    obs, reward, terminated, _, info = env.step(RIGHT)
    assert info["state"] == (9, 9) and terminated and reward == -0.05 + 1000.0 and obs == 99
    env_no_alias = make(alias=False)
    assert env_no_alias.reset(options={"state": (8, 9)})[0] == 98


def test_reset_rejects_puddle_and_goal():
    env = make()
    for bad in ((3, 2), (9, 9), (10, 0)):
        with pytest.raises(ValueError):
            env.reset(options={"state": bad})


def test_exact_model_matches_spec():
    m = pj.exact_model(p_jump=0.2, alias=True)
    assert m.P.shape == (100, 5, 100) and np.allclose(m.P.sum(axis=2), 1.0)
    assert m.P[pj.state_index(4, 1), JUMP, pj.state_index(4, 3)] == pytest.approx(0.2)
    assert m.P[pj.state_index(4, 1), JUMP, pj.state_index(4, 1)] == pytest.approx(0.8)
    assert m.P[pj.state_index(4, 1), UP, pj.state_index(4, 1)] == 1.0
    assert m.R[pj.state_index(8, 9), RIGHT] == pytest.approx(999.95)
    assert m.R[pj.state_index(0, 0), UP] == pytest.approx(-0.05)
    assert m.start == 0 and m.terminal == (99,)
    assert m.obs_of_state[98] == 89 and m.obs_of_state[89] == 89
    assert (np.delete(m.obs_of_state, 98) == np.delete(np.arange(100), 98)).all()


def test_gymnasium_registration_and_checker():
    env = gym.make("pba_bench/PuddleJump-v0", p_jump=0.5, max_episode_steps=7)
    check_env(env.unwrapped)
    env.reset(seed=0)
    truncated = False
    for _ in range(7):
        *_, terminated, truncated, _ = env.step(DOWN)  # stays at (0,0): never terminates
    assert truncated and not terminated
