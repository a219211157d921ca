"""Shaping on vectorised envs: a VecEnv of k shaped envs is, env by env, k single shaped envs.

Under autoreset each env's wrapper sees its own episode boundaries: PBRS sets phi(terminal) = 0
only on termination (a truncated step keeps phi(s')), look-back's previous phi restarts at 0 in
each new episode, and the env's own reward travels unshaped in ``info["env_reward"]``.
Stable-Baselines3's VecEnvs keep rewards in a float32 buffer, so the shaped reward is compared
with the single env's float64 reward rounded once to float32 (bit for bit); the env's reward in
the info dict is compared as it is.
"""

import numpy as np
import pytest

from pba_bench import potentials
from pba_bench.envs import registry
from pba_bench.envs.gym_env import GymConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.trainers.episodes import make_recorded_env

pytest.importorskip("stable_baselines3")
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv  # noqa: E402

CARTPOLE = GymConfig(id="CartPole-v1", state_potential="pba_bench.suite.cartpole:upright",
                        action_potential="pba_bench.suite.cartpole:push_under_the_lean")
K, STEPS, SEED = 3, 400, 11


def _make(env_cfg, scheme_name: str, gamma: float):
    scheme = potentials.as_scheme(scheme_name, env_cfg)
    return make_recorded_env(env_cfg, registry.spec(env_cfg.name), scheme, gamma)


def _actions(env_cfg) -> np.ndarray:
    """A fixed action sequence per env: (STEPS, K) of the env's action space."""
    rng = np.random.default_rng(5)
    space = registry.spaces(env_cfg)[1]
    if type(space).__name__ == "Discrete":
        return rng.integers(space.n, size=(STEPS, K))
    return rng.uniform(-1.5, 1.5, size=(STEPS, K, *space.shape)).astype(space.dtype)


def _single(env_cfg, scheme_name: str, gamma: float, actions: np.ndarray):
    """Each env on its own: reset with seed SEED + i (as a VecEnv's ``seed(SEED)`` gives env i),
    then without a seed after each episode (as its autoreset does)."""
    rewards, env_rewards, dones = np.zeros((STEPS, K)), np.zeros((STEPS, K)), np.zeros((STEPS, K), dtype=bool)
    for i in range(K):
        env = _make(env_cfg, scheme_name, gamma)
        env.reset(seed=SEED + i)
        for t in range(STEPS):
            _, r, term, trunc, info = env.step(actions[t, i])
            rewards[t, i], env_rewards[t, i], dones[t, i] = r, info["env_reward"], term or trunc
            if term or trunc:
                env.reset()
        env.close()
    return rewards, env_rewards, dones


def _vectorised(vec_class, env_cfg, scheme_name: str, gamma: float, actions: np.ndarray):
    vec = vec_class([lambda: _make(env_cfg, scheme_name, gamma) for _ in range(K)])
    try:
        vec.seed(SEED)
        vec.reset()
        rewards, env_rewards = np.zeros((STEPS, K), np.float32), np.zeros((STEPS, K))
        dones = np.zeros((STEPS, K), dtype=bool)
        for t in range(STEPS):
            _, r, done, infos = vec.step(actions[t])
            rewards[t], dones[t] = r, done
            env_rewards[t] = [info["env_reward"] for info in infos]
        return rewards, env_rewards, dones
    finally:
        vec.close()


CASES = [(CARTPOLE, "pbrs", 0.98), (CARTPOLE, "back", 0.98),
         (MountainCarConfig(max_episode_steps=60), "pbrs", 0.99), (MountainCarConfig(max_episode_steps=60), "back", 0.99)]


@pytest.mark.parametrize("vec_class", [DummyVecEnv, SubprocVecEnv], ids=["dummy", "subproc"])
@pytest.mark.parametrize("env_cfg,scheme_name,gamma", CASES, ids=["cartpole-pbrs", "cartpole-back",
                                                                  "mountain_car-pbrs", "mountain_car-back"])
def test_a_vec_env_of_k_shaped_envs_gives_each_envs_rewards_bit_for_bit(vec_class, env_cfg, scheme_name, gamma):
    actions = _actions(env_cfg)
    rewards, env_rewards, dones = _single(env_cfg, scheme_name, gamma, actions)
    assert dones.sum(axis=0).min() >= 3  # several resets in every env: the boundaries are exercised
    vec_rewards, vec_env_rewards, vec_dones = _vectorised(vec_class, env_cfg, scheme_name, gamma, actions)
    assert np.array_equal(vec_dones, dones)
    assert np.array_equal(vec_env_rewards, env_rewards)
    assert np.array_equal(vec_rewards, rewards.astype(np.float32))
    assert not np.array_equal(rewards, env_rewards)  # the shaping is there


def test_look_back_restarts_and_pbrs_keeps_phi_on_truncation_across_autoresets():
    """By hand on MountainCar's time limit (every episode truncated, none terminated): PBRS's
    last step of an episode keeps gamma*phi(s'), and look-back's first step of the next episode
    subtracts nothing (phi(s_-1, a_-1) = 0)."""
    env_cfg, gamma = MountainCarConfig(max_episode_steps=5), 0.99
    scheme = potentials.as_scheme("pbrs", env_cfg)
    vec = DummyVecEnv([lambda: _make(env_cfg, "pbrs", gamma)])
    vec.seed(0)
    obs = vec.reset()
    for t in range(5):
        obs2, r, done, infos = vec.step(np.zeros((1, 1), np.float32))
        last = infos[0].get("terminal_observation", obs2[0])
        expected = infos[0]["env_reward"] + gamma * scheme.potential(last, {}) - scheme.potential(obs[0], {})
        assert r[0] == np.float32(expected)
        obs = obs2
    assert done[0] and infos[0]["TimeLimit.truncated"]
    vec.close()

    back = potentials.as_scheme("back", env_cfg)
    vec = DummyVecEnv([lambda: _make(env_cfg, "back", gamma)])
    vec.seed(0)
    obs = vec.reset()
    a, previous = np.full((1, 1), 0.5, np.float32), None
    for t in range(6):  # step 6 is the first of the second episode
        obs2, r, done, infos = vec.step(a)
        phi = back.potential(obs[0], {}, a[0])
        prev = 0.0 if t in (0, 5) else back.potential(previous, {}, a[0])
        assert r[0] == np.float32(infos[0]["env_reward"] + phi - prev / gamma)
        previous, obs = obs[0], obs2
    vec.close()
