"""Evaluation episodes (``eval_every``): when they happen, what they record, and that training never sees them."""

import numpy as np
import pytest
import torch

from pba_bench import files
from pba_bench.config import AcNNConfig
from pba_bench.trainers.ac_tabular import AcTabularConfig
from pba_bench.trainers.soft_q import SoftQConfig
from pba_bench.envs import registry
from pba_bench.envs.gym_env import GymConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.trainers import ac_nn, ac_tabular, evaluation, soft_q
from pba_bench.trainers.spaces import action_head, observation_encoder

CARTPOLE = GymConfig(id="CartPole-v1", max_episode_steps=60, reward_threshold=50.0,
                     state_potential="pba_bench.examples.cartpole:upright",
                     action_potential="pba_bench.examples.cartpole:push_under_the_lean")
LAKE = GymConfig(id="FrozenLake-v1", kwargs={"map_name": "8x8"}, reward_threshold=0.7,
                 state_potential="pba_bench.suite.frozen_lake_8x8:closer_to_goal_8x8")
CARTPOLE_SPACES = registry.spaces(CARTPOLE)
MOUNTAIN_CAR_SPACES = registry.spaces(MountainCarConfig())


def test_points_are_every_kth_episode_and_the_last():
    assert evaluation.Plan(3, 5).points(10) == [3, 6, 9, 10]
    assert evaluation.Plan(5, 5).points(10) == [5, 10]
    assert evaluation.Plan(0, 5).points(10) == []
    assert evaluation.segments(10, 4, evaluation.Plan(3, 5)) == [(0, 3), (3, 1), (4, 2), (6, 2), (8, 1), (9, 1)]
    assert evaluation.segments(7, 3, evaluation.Plan()) == [(0, 3), (3, 3), (6, 1)]


def test_evaluation_seeds_are_their_own_stream():
    assert evaluation.seeds(0, 3) == evaluation.seeds(0, 3) != evaluation.seeds(1, 3)
    assert len(set(evaluation.seeds(0, 50))) == 50


def _curve_bytes(result):
    return files.curve_csv_text(result.curve)


@pytest.mark.parametrize("scheme", ["none", "ahead", "back"])
def test_ac_nn_training_is_the_same_bytes_with_evaluation_on_and_off(scheme):
    algo = AcNNConfig(lr_actor=1e-3, lr_critic=3e-3, hidden=[16])
    off = ac_nn.train_batch(CARTPOLE, [ac_nn.Member(scheme, algo, s) for s in (0, 1)], 7)
    on = ac_nn.train_batch(CARTPOLE, [ac_nn.Member(scheme, algo, s) for s in (0, 1)], 7,
                           evaluation=evaluation.Plan(3, 4))
    for a, b in zip(off, on):
        assert _curve_bytes(a) == _curve_bytes(b)
        assert all(a.params[k].tobytes() == b.params[k].tobytes() for k in ("actor", "critic"))
        assert a.evaluation is None
        assert b.evaluation["episode"].tolist() == [3, 6, 7]
        assert b.evaluation["env_steps"][-1] == b.env_steps
        assert b.evaluation["env_steps"][0] == b.curve["length"][:3].sum()


def test_the_last_evaluation_is_the_final_policy_run_on_the_evaluation_seeds():
    algo = AcNNConfig(lr_actor=1e-3, lr_critic=3e-3, hidden=[16])
    result = ac_nn.train(CARTPOLE, "pbrs", algo, 4, 5, evaluation=evaluation.Plan(5, 6))
    nets = ac_nn.FusedNets([ac_nn.init_networks(0, [16], "float32", 4, 2)], "float32")
    nets.p[0] = np.concatenate([result.params["actor"], result.params["critic"]])
    encode, _ = observation_encoder(CARTPOLE_SPACES[0])
    head = action_head(CARTPOLE_SPACES[1])
    again = evaluation.run_episodes(CARTPOLE, ac_nn.deterministic_policy(nets, 0, encode, head), 4, 6, head.for_env)
    assert result.evaluation["return_mean"][-1] == again["return"].mean()
    assert result.evaluation["length_mean"][-1] == again["length"].mean()


def test_the_evaluation_policy_is_the_networks_argmax_and_mean():
    policy, value = ac_nn.init_networks(2, [8, 8], "float64", 2, 2)
    nets = ac_nn.FusedNets([(policy, value)], "float64")
    x = np.random.default_rng(0).uniform(-1, 1, (5, 2))
    with torch.no_grad():
        expected = policy(torch.from_numpy(x)).numpy()
    assert np.abs(nets.policy_outputs(0, x) - expected).max() < 1e-12
    gaussian = action_head(MOUNTAIN_CAR_SPACES[1])
    encode, _ = observation_encoder(MOUNTAIN_CAR_SPACES[0])
    obs = np.array([[-0.5, 0.0], [0.3, 0.05]])
    act = ac_nn.deterministic_policy(nets, 0, encode, gaussian)(obs)
    assert np.array_equal(act, gaussian.env_actions(nets.policy_outputs(0, encode(obs))[:, :1]))


@pytest.mark.parametrize("trainer, algo, scheme", [(ac_tabular.train, AcTabularConfig(gamma=0.99), "pbrs"),
                                                   (ac_tabular.train_reference, AcTabularConfig(gamma=0.99), "pbrs"),
                                                   (soft_q.train, SoftQConfig(), "pbrs"),
                                                   (soft_q.train_reference, SoftQConfig(), "none")])
def test_tabular_training_is_the_same_bytes_with_evaluation_on_and_off(trainer, algo, scheme):
    off = trainer(LAKE, scheme, algo, 3, 40)
    on = trainer(LAKE, scheme, algo, 3, 40, evaluation=evaluation.Plan(15, 20))
    assert _curve_bytes(off) == _curve_bytes(on)
    assert all(np.array_equal(off.params[k], on.params[k]) for k in off.params)
    assert on.evaluation["episode"].tolist() == [15, 30, 40]
    table = on.params.get("theta", on.params.get("Q"))
    again = evaluation.run_episodes(LAKE, evaluation.greedy_table_policy(table), 3, 20)
    assert on.evaluation["return_mean"][-1] == again["return"].mean()
    assert on.evaluation["terminated_share"][-1] == again["terminated"].mean()


def test_sb3_training_is_the_same_bytes_with_evaluation_on_and_off():
    pytest.importorskip("stable_baselines3")
    from pba_bench.config import Sb3Config
    from pba_bench.trainers import sb3

    algo = Sb3Config(name="sb3_a2c")
    off = sb3.train(CARTPOLE, "back", algo, 0, 6)
    on = sb3.train(CARTPOLE, "back", algo, 0, 6, evaluation=evaluation.Plan(2, 3))
    assert _curve_bytes(off) == _curve_bytes(on)
    assert on.evaluation["episode"].tolist() == [2, 4, 6]
    assert (on.evaluation["length_mean"] >= 1).all()


def test_a_run_writes_eval_csv_and_its_summary_and_a_rerun_without_removes_it(tmp_path):
    from composing import compose

    from pba_bench import runner

    overrides = ["env=frozen_lake_8x8", "algo=ac_tabular", "scheme=pbrs", "episodes=30", "eval_episodes=7"]
    summary = runner.run(compose([*overrides, "eval_every=10"]), tmp_path)
    table = files.read_record_file(tmp_path / files.EVAL, lambda b: b.decode())
    assert table.splitlines()[0] == ",".join(evaluation.COLUMNS) and len(table.splitlines()) == 4
    assert summary["eval_points"] == 3 and 0.0 <= summary["final_eval_return"] <= 1.0
    summary = runner.run(compose(overrides), tmp_path)
    assert not (tmp_path / files.EVAL).exists() and "final_eval_return" not in summary


@pytest.mark.parametrize("override, message", [("eval_every=-1", "eval_every=-1 is not allowed: an integer >= 0"),
                                               ("eval_episodes=0", "eval_episodes=0 is not allowed: an integer >= 1")])
def test_bad_evaluation_keys_are_one_line(override, message):
    from composing import compose

    from pba_bench import build
    from pba_bench.errors import ConfigError

    with pytest.raises(ConfigError, match=message):
        build.check(compose([override]))


def test_a_whole_rerun_compares_eval_csv_too(tmp_path):
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    from composing import compose

    from pba_bench import runner

    run = tmp_path / "run"
    runner.run(compose(["env=frozen_lake_8x8", "algo=ac_tabular", "episodes=20", "eval_every=10", "eval_episodes=5"]), run)
    (run / ".hydra").mkdir()
    rerun = [sys.executable, "-m", "pba_bench.rerun", str(run)]
    ok = subprocess.run(rerun, capture_output=True, text=True, cwd=Path(__file__).parent)
    assert ok.returncode == 0 and "curve.csv and eval.csv match bit for bit" in ok.stdout, ok.stdout + ok.stderr
    shutil.copy(run / files.EVAL, tmp_path / "kept")
    (run / files.EVAL).write_text((tmp_path / "kept").read_text().replace(",0.0,", ",0.5,", 1) + "\n")
    bad = subprocess.run(rerun, capture_output=True, text=True)
    assert bad.returncode == 1 and "DIFFER from the stored ones" in bad.stdout, bad.stdout
