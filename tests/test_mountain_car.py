"""The batched mountain car equals gymnasium's MountainCarContinuous-v0 bit for bit."""

import gymnasium as gym
import numpy as np
import pytest

from pba_bench.envs.mountain_car import BatchedMountainCar


def policies(kind, rng, steps):
    if kind == "random":
        return rng.uniform(-1, 1, steps)
    if kind == "wall":  # full throttle left: hits the left wall (velocity zeroed) again and again
        return -np.ones(steps)
    if kind == "goal":  # bang-bang on the sign of velocity: reaches the goal in ~100 steps
        return None
    if kind == "extremes":
        return rng.choice([-1.0, 1.0, 0.0, -0.999999, 1e-8], steps)
    raise ValueError(kind)


def run_gym(seed, kind, steps):
    env = gym.make("MountainCarContinuous-v0")
    rng = np.random.default_rng(100 + seed)
    fixed = policies(kind, rng, steps)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for t in range(steps):
        a = (1.0 if obs[1] >= 0 else -1.0) if fixed is None else fixed[t]
        obs, r, term, trunc, _ = env.step(np.array([a], dtype=np.float32))
        out.append((obs, r, term, trunc, np.float32(a)))
        if term or trunc:
            obs, _ = env.reset()
            out.append(obs)
    return out


@pytest.mark.parametrize("kind", ["random", "wall", "goal", "extremes"])
def test_batched_env_equals_gymnasium_bitwise(kind):
    seeds = [0, 1, 2, 3]
    steps = 2500
    expected = [run_gym(s, kind, steps) for s in seeds]
    env = BatchedMountainCar(seeds)
    env.reset(range(len(seeds)))
    cursors = [0] * len(seeds)
    for i in range(len(seeds)):
        assert np.array_equal(env.observe()[i], expected[i][0])
        cursors[i] = 1
    episode_ends = 0
    for _ in range(steps):
        actions = np.array([expected[i][cursors[i]][4] for i in range(len(seeds))], dtype=np.float32)
        obs, reward, term, trunc = env.step(actions)
        for i in range(len(seeds)):
            e_obs, e_r, e_term, e_trunc, _ = expected[i][cursors[i]]
            assert np.array_equal(obs[i], e_obs) and obs.dtype == e_obs.dtype
            assert reward[i] == e_r and term[i] == e_term and trunc[i] == e_trunc
            cursors[i] += 1
            if term[i] or trunc[i]:
                episode_ends += 1
                env.reset([i])
                assert np.array_equal(env.observe()[i], expected[i][cursors[i]])
                cursors[i] += 1
    if kind == "goal":
        assert episode_ends >= 4 * 10  # many goal-reaching episodes, each checked
    if kind == "wall":
        assert episode_ends >= 4  # time-limit truncations at 999 steps


def test_inactive_agents_keep_their_state():
    env = BatchedMountainCar([0, 1])
    env.reset([0, 1])
    before = env.observe().copy()
    env.step(np.array([1.0, 1.0], np.float32), active=np.array([True, False]))
    after = env.observe()
    assert not np.array_equal(after[0], before[0]) and np.array_equal(after[1], before[1])
    assert env.elapsed.tolist() == [1, 0]


def test_action_cost_scales_the_squared_action():
    env = BatchedMountainCar([0], action_cost=1.0)
    env.reset([0])
    _, reward, _, _ = env.step(np.array([0.5], np.float32))
    assert reward[0] == -0.25
