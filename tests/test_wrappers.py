"""Shaping wrappers: Gymnasium-valid, and the same shaped reward as the trainers, step by step."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from pba_bench import paper_potentials as pp
from pba_bench.config import AcNNConfig
from pba_bench.trainers.ac_tabular import AcTabularConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.envs import mountain_car as mc
from pba_bench.errors import PotentialError
from pba_bench.trainers import ac_tabular
from pba_bench.wrappers import LookBackAdvice, PotentialShaping

WRAPPERS = {"pbrs": (PotentialShaping, {"puddle_jump": pp.puddle_jump_pbrs, "mountain_car": pp.mountain_car_pbrs}),
            "back": (LookBackAdvice, {"puddle_jump": pp.puddle_jump_pba, "mountain_car": pp.mountain_car_pba})}


class ReplayEnv(gym.Env):
    """Replays a trainer's recorded trajectory: the same observations, infos, rewards and endings."""

    def __init__(self, steps, observation_space, action_space):
        self.steps, self.observation_space, self.action_space = steps, observation_space, action_space
        self.k = 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        step = self.steps[self.k]
        return step["obs"], step["info"]

    def step(self, action):
        step = self.steps[self.k]
        assert np.array_equal(action, step["action"])
        self.k += 1
        return step["next_obs"], step["reward"], step["terminated"], step["truncated"], step["next_info"]


def replay(steps, wrapped):
    """Drive ``wrapped`` (over a ReplayEnv of ``steps``) with the recorded actions; its rewards and infos."""
    rewards, infos = [], []
    wrapped.reset()
    for step in steps:
        _, reward, terminated, truncated, info = wrapped.step(step["action"])
        rewards.append(reward)
        infos.append(info)
        if (terminated or truncated) and len(rewards) < len(steps):
            wrapped.reset()
    return rewards, infos


@pytest.mark.parametrize("alias", [True, False])
@pytest.mark.parametrize("scheme", ["pbrs", "back"])
def test_gridworld_wrapper_reward_equals_the_trainers_shaped_reward(scheme, alias):
    steps = []
    env = PuddleJumpConfig(alias=alias, max_episode_steps=200)
    ac_tabular.train_reference(env, scheme, AcTabularConfig(gamma=0.9), 5, 30, on_step=steps.append)
    assert any(s["terminated"] for s in steps) and any(s["truncated"] for s in steps)  # both endings
    real = gym.make("pba_bench/PuddleJump-v0", alias=alias)
    wrapper, potential = WRAPPERS[scheme]
    wrapped = wrapper(ReplayEnv(steps, real.observation_space, real.action_space), potential["puddle_jump"], 0.9)
    rewards, infos = replay(steps, wrapped)
    assert rewards == [s["shaped_reward"] for s in steps]  # exactly, every step
    assert [i["env_reward"] for i in infos] == [s["reward"] for s in steps]


@pytest.mark.slow  # four 999-step episodes of the plain torch loop; the gridworld's twin above is quick
@pytest.mark.parametrize("scheme", ["pbrs", "back"])
def test_mountain_car_wrapper_reward_equals_the_trainers_shaped_reward(scheme):
    from pba_bench.trainers import ac_nn

    steps = []
    # seed 3, look-back: four episodes that end at the goal and at the time limit
    ac_nn.train_reference(MountainCarConfig(), scheme, AcNNConfig(), 3, 4, on_step=steps.append)
    assert any(s["truncated"] for s in steps)
    if scheme == "back":
        assert any(s["terminated"] for s in steps)
    real = gym.make(mc.GYM_ID)
    wrapper, potential = WRAPPERS[scheme]
    wrapped = wrapper(ReplayEnv(steps, real.observation_space, real.action_space), potential["mountain_car"], 0.99)
    rewards, infos = replay(steps, wrapped)
    assert rewards == [s["shaped_reward"] for s in steps]
    assert [i["env_reward"] for i in infos] == [s["reward"] for s in steps]


@pytest.mark.filterwarnings("ignore:.*is different from the unwrapped version")  # a wrapper is the point
@pytest.mark.parametrize("scheme", ["pbrs", "back"])
@pytest.mark.parametrize("env_id, env_name", [("pba_bench/PuddleJump-v0", "puddle_jump"), (mc.GYM_ID, "mountain_car")])
def test_wrappers_pass_gymnasiums_env_checker(scheme, env_id, env_name):
    wrapper, potential = WRAPPERS[scheme]
    check_env(wrapper(gym.make(env_id).unwrapped, potential[env_name], 0.99), skip_render_check=True)


def test_pbrs_terms_by_hand_and_zero_terminal_potential():
    def phi(obs, info):
        assert info["state"] != (9, 9), "a potential is never evaluated at the terminal goal"
        return 10.0 + info["state"][0]

    env = PotentialShaping(gym.make("pba_bench/PuddleJump-v0", p_jump=1.0).unwrapped, phi, gamma=0.5)
    env.reset(options={"state": (9, 8)})
    _, r, terminated, _, info = env.step(0)  # up from (9,8) reaches the goal (9,9): phi(goal) = 0
    assert terminated and r == info["env_reward"] + (0.5 * 0.0 - 19.0)
    env.reset(options={"state": (3, 5)})
    _, r, _, _, info = env.step(3)  # right: (3,5) -> (4,5)
    assert r == info["env_reward"] + (0.5 * 14.0 - 13.0)


def test_look_back_remembers_one_step_and_forgets_it_on_reset():
    advice = lambda obs, action, info: float(action) + 1.0  # noqa: E731
    env = LookBackAdvice(gym.make("pba_bench/PuddleJump-v0").unwrapped, advice, gamma=0.5)
    env.reset(options={"state": (3, 5)})
    _, r1, _, _, i1 = env.step(3)
    _, r2, _, _, i2 = env.step(1)
    assert r1 == i1["env_reward"] + (4.0 - 0.0 / 0.5) and r2 == i2["env_reward"] + (2.0 - 4.0 / 0.5)
    env.reset(options={"state": (3, 5)})
    _, r3, _, _, i3 = env.step(0)
    assert r3 == i3["env_reward"] + (1.0 - 0.0 / 0.5)  # phi(s_-1, a_-1) = 0 again after reset


def test_stacked_wrappers_keep_the_envs_own_reward():
    base = gym.make("pba_bench/PuddleJump-v0").unwrapped
    env = LookBackAdvice(PotentialShaping(base, pp.puddle_jump_pbrs, 1.0), pp.puddle_jump_pba, 1.0)
    env.reset()
    _, _, _, _, info = env.step(3)
    assert info["env_reward"] == -0.05


@pytest.mark.parametrize("bad, what", [(float("nan"), "nan"), (float("inf"), "inf"), (np.array([1.0, 2.0]), "non-scalar"),
                                       ("high", "'high'")])
def test_a_bad_potential_fails_on_the_first_step_naming_wrapper_and_value(bad, what):
    def bad_potential(obs, *rest):
        return bad

    pbrs = PotentialShaping(gym.make("pba_bench/PuddleJump-v0").unwrapped, bad_potential, 1.0)
    with pytest.raises(PotentialError, match="PotentialShaping") as err:
        pbrs.reset()  # PBRS evaluates phi(s_0) at reset: the first use
    assert what in str(err.value) and "bad_potential" in str(err.value)
    back = LookBackAdvice(gym.make("pba_bench/PuddleJump-v0").unwrapped, bad_potential, 1.0)
    back.reset()
    with pytest.raises(PotentialError, match="LookBackAdvice") as err:
        back.step(0)
    assert what in str(err.value)


def test_step_before_reset_and_bad_gamma_are_clear_errors():
    with pytest.raises(gym.error.ResetNeeded):
        PotentialShaping(gym.make("pba_bench/PuddleJump-v0").unwrapped, pp.puddle_jump_pbrs, 1.0).step(0)
    with pytest.raises(ValueError, match="gamma=0"):
        LookBackAdvice(gym.make("pba_bench/PuddleJump-v0").unwrapped, pp.puddle_jump_pba, 0.0)
