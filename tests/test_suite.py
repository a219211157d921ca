"""The suite's potentials at hand-computed states, and each task composes from its YAML (issue 16)."""

import math

import numpy as np
import pytest

from pba_bench.suite import acrobot, cartpole, frozen_lake_8x8, mountain_car_v0


def test_mountain_car_energy_by_hand():
    e_goal = 0.0025 / 3 * (math.sin(1.5) + 1)
    assert mountain_car_v0.energy(np.array([-math.pi / 6, 0.0]), {}) == pytest.approx(-0.0025 / 3 / e_goal)
    assert mountain_car_v0.energy(np.array([0.5, 0.0]), {}) == pytest.approx(0.0025 / 3 * math.sin(1.5) / e_goal)
    assert mountain_car_v0.energy(np.array([0.0, 0.05]), {}) == pytest.approx(0.5 * 0.05 ** 2 / e_goal)


@pytest.mark.parametrize("v, action, expected", [(0.01, 2, 1.0), (0.01, 0, 0.0), (-0.01, 0, 1.0), (-0.01, 2, 0.0),
                                                 (0.01, 1, 0.0), (0.0, 0, 1.0), (0.0, 2, 1.0), (0.0, 1, 0.0)])
def test_mountain_car_push_along_velocity(v, action, expected):
    assert mountain_car_v0.push_along_velocity(np.array([-0.5, v]), action, {}) == expected


def test_acrobot_potentials_by_hand():
    hanging = np.array([1.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # both links straight down
    assert acrobot.tip_height(hanging, {}) == -2.0
    up = np.array([-1.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # first link up, second in line with it
    assert acrobot.tip_height(up, {}) == 2.0
    swinging = np.array([1.0, 0.0, 1.0, 0.0, 0.0, 0.7])
    assert [acrobot.torque_along_swing(swinging, a, {}) for a in (0, 1, 2)] == [0.0, 0.0, 1.0]
    swinging[5] = -0.7
    assert [acrobot.torque_along_swing(swinging, a, {}) for a in (0, 1, 2)] == [1.0, 0.0, 0.0]


def test_cartpole_potentials_by_hand():
    assert cartpole.upright(np.array([0.0, 0.0, 0.0, 0.0]), {}) == 1.0
    assert cartpole.upright(np.array([0.0, 0.0, -0.2095, 0.0]), {}) == pytest.approx(0.0)
    leaning_right = np.array([0.0, 0.0, 0.05, 0.0])
    assert (cartpole.push_under_the_lean(leaning_right, 1, {}), cartpole.push_under_the_lean(leaning_right, 0, {})) == (1.0, 0.0)


def test_frozen_lake_8x8_distance_by_hand():
    assert frozen_lake_8x8.closer_to_goal_8x8(0, {}) == -1.0
    assert frozen_lake_8x8.closer_to_goal_8x8(63, {}) == 0.0
    assert frozen_lake_8x8.closer_to_goal_8x8(7, {}) == pytest.approx(-0.5)  # top-right: 7 rows from the goal


@pytest.mark.parametrize("task, scheme", [("mountain_car_v0", "back"), ("acrobot", "ahead"), ("cartpole", "back"),
                                          ("frozen_lake_8x8", "pbrs")])
def test_each_task_composes_with_its_potentials_and_passes_the_checks(task, scheme):
    from composing import compose

    from pba_bench import build

    env, built, _ = build.check(compose([f"env={task}", "algo=ac_nn", f"scheme={scheme}"]))
    assert env.name == "gym" and built.potential is not None
