"""algo=sb3_dqn: look-ahead advice by biased action selection, checked by hand on a tiny env."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from pba_bench import potentials
from pba_bench.config import Sb3Config
from pba_bench.envs.gym_env import GymConfig

pytest.importorskip("stable_baselines3")

GO_RIGHT = potentials.resolve("pba_bench.examples.corridor:go_right", "action")  # phi(s, a) = 1 for right (1)


def _model(bias: tuple[float, float]):
    """An AdvisedDQN on the corridor whose Q(s, .) is ``bias`` in every state (last layer zeroed)."""
    from pba_bench.trainers.sb3_advice import AdvisedDQN

    model = AdvisedDQN("MlpPolicy", gym.make("pba_bench.examples.corridor:Corridor-v0", max_episode_steps=20),
                       potential=GO_RIGHT, gamma=0.5, seed=0, device="cpu", learning_starts=0)
    for net in (model.q_net, model.q_net_target):
        last = net.q_net[-1]
        with th.no_grad():
            last.weight.zero_()
            last.bias.copy_(th.tensor(bias))
    return model


def test_the_greedy_action_is_the_argmax_of_q_plus_phi_in_every_path_sb3_acts_by():
    obs = np.array([0, 3, 5])
    # Q = (0.5, 0): plain argmax left; Q + phi = (0.5, 1): right
    model = _model((0.5, 0.0))
    assert (model.predict(obs, deterministic=True)[0] == 1).all()
    model.exploration_rate = 0.0  # collection: DQN's predict with its epsilon branch closed
    assert (model.predict(obs, deterministic=False)[0] == 1).all()
    # Q = (1.5, 0): Q + phi = (1.5, 1): left, the advice outweighed
    assert (_model((1.5, 0.0)).predict(obs, deterministic=True)[0] == 0).all()


def test_the_td_target_by_hand():
    from types import SimpleNamespace

    model = _model((0.5, 0.0))  # target net: Q^-(s', .) = (0.5, 0)
    batch = SimpleNamespace(observations=th.tensor([[2], [4]]), next_observations=th.tensor([[3], [5]]),
                            actions=th.tensor([[0], [1]]), rewards=th.tensor([[-1.0], [-1.0]]),
                            dones=th.tensor([[0.0], [1.0]]))
    y = model.advised_target(batch).numpy().ravel()
    # row 0: -1 + 0.5 * max(0.5 + 0, 0 + 1) - phi(2, left) = -1 + 0.5 - 0 = -0.5
    # row 1: terminal: -1 + 0 - phi(4, right) = -2
    assert np.allclose(y, [-0.5, -2.0])


def test_sb3_dqn_runs_every_potential_scheme_and_ahead_changes_what_it_does():
    from pba_bench.trainers import sb3

    env = GymConfig(id="pba_bench.examples.corridor:Corridor-v0", max_episode_steps=30)
    algo = Sb3Config(name="sb3_dqn", hyperparams={"learning_starts": 10, "exploration_fraction": 0.05})
    schemes = {"none": "none", "pbrs": potentials.Scheme("pbrs", potentials.resolve(
        "pba_bench.examples.corridor:closer", "state")), "back": potentials.Scheme("back", GO_RIGHT),
               "ahead": potentials.Scheme("ahead", GO_RIGHT)}
    lengths = {name: sb3.train(env, scheme, algo, 0, 12).curve["length"] for name, scheme in schemes.items()}
    assert all(len(v) == 12 for v in lengths.values())
    assert lengths["ahead"][-4:].mean() < lengths["none"][-4:].mean()  # advised to the goal, right away
