"""The env layer: every registered env runs every algo its spaces allow through the CLI; env=gym
takes any Gymnasium id (a user's module:Name-v0 too); the compiled tabular loops replay
gymnasium's own sampling; the neural trainer reads any Box/Discrete spaces; bad input is one line."""

import json
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from composing import ALGO_NEEDS, algo_overrides, compose

from pba_bench import build, exact, files, potentials, runner
from pba_bench.config import AcNNConfig
from pba_bench.trainers.ac_tabular import AcTabularConfig
from pba_bench.trainers.soft_q import SoftQConfig
from pba_bench.envs import gym_env, registry, tabular
from pba_bench.envs.gym_env import GymConfig
from pba_bench.errors import ConfigError
from pba_bench.examples import corridor
from pba_bench.trainers import ac_nn, ac_tabular, soft_q
from pba_bench.trainers import registry as algo_registry

CORRIDOR = "pba_bench.examples.corridor"
CORRIDOR_POTENTIALS = [f"scheme.state_potential={CORRIDOR}:closer", f"scheme.action_potential={CORRIDOR}:go_right"]
# Runnable overrides for every registered env: a new env adds its own here, and the registry test
# below then runs it with every algo its spaces allow.
EXAMPLES = {
    "puddle_jump": [[]],
    "mountain_car": [[]],
    "gym": [["env.id=CartPole-v1", "scheme.state_potential=pba_bench.examples.cartpole:upright",
             "scheme.action_potential=pba_bench.examples.cartpole:push_under_the_lean"],
            ["env.id=FrozenLake-v1", *CORRIDOR_POTENTIALS],
            [f"env.id={CORRIDOR}:Corridor-v0", *CORRIDOR_POTENTIALS]],
}
CASES = [(name, overrides) for name in registry.ENVS for overrides in EXAMPLES.get(name, [None])]


def _supported(name: str, overrides: list[str]) -> list[str]:
    algos = []
    for algo in algo_registry.ALGOS:
        try:
            build.check_spaces(algo, build.to_objects(compose([f"env={name}", *algo_overrides(algo), *overrides]))[0])
            algos.append(algo)
        except ConfigError as exc:
            assert "is not allowed" in str(exc) and "\n" not in str(exc)
    return algos


@pytest.mark.parametrize("name, overrides", CASES, ids=[f"{n}:{o[0] if o else ''}" for n, o in CASES])
def test_every_env_runs_every_algo_it_supports(tmp_path, name, overrides):
    """In-process, as a run would (one run per algo and scheme); the CLI sweep below covers the path
    from argv, whose code does not depend on the env."""
    assert overrides is not None, f"env={name} has no example in EXAMPLES"
    algos = _supported(name, overrides)
    assert "ac_nn" in algos and "sb3_a2c" in algos  # every env here has Box or Discrete spaces
    for algo in algos:
        for scheme in ("none", "pbrs"):
            summary = runner.run(compose([f"env={name}", *overrides, *algo_overrides(algo), f"scheme={scheme}", "episodes=2",
                                          "env.max_episode_steps=12"]), tmp_path / f"{algo}_{scheme}")
            assert summary["episodes"] == 2 and (tmp_path / f"{algo}_{scheme}" / files.CURVE).is_file()


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_a_cli_sweep_runs_every_algo_an_env_supports(tmp_path):
    name, overrides = "gym", EXAMPLES["gym"][0]  # CartPole: every algo but the tabular ones
    # (algo=external's own key cannot be swept beside the others; tests/test_external.py sweeps it)
    algos = [a for a in _supported(name, overrides) if a not in ALGO_NEEDS]
    proc = subprocess.run([sys.executable, "-m", "pba_bench.cli", "-m", f"env={name}", *overrides,
                           f"algo={','.join(algos)}", "scheme=none,pbrs", "episodes=2", "env.max_episode_steps=12",
                           "name=registry"], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    sweep_dir = tmp_path / "outputs/sweeps/registry"
    summaries = [json.loads(p.read_text()) for p in sweep_dir.glob("*/summary.json")]
    assert len(summaries) == 2 * len(algos) and all(s["episodes"] == 2 for s in summaries)
    assert (sweep_dir / "convergence_table.md").is_file()


# --- compiled tabular loops replay gymnasium --------------------------------------------------

def _pot(kind, fn):
    return potentials.Potential(path=f"test:{fn.__name__}", kind=kind, fn=fn)


SCHEMES = {"none": None, "pbrs": _pot("state", corridor.closer), "ahead": _pot("action", corridor.go_right),
           "back": _pot("action", corridor.go_right)}
TOY_TEXT = [("FrozenLake-v1", {}), ("FrozenLake-v1", {"map_name": "8x8"}), ("CliffWalking-v1", {}),
            ("CliffWalking-v1", {"is_slippery": True}), ("Taxi-v4", {})]


@pytest.mark.parametrize("env_id, kwargs", TOY_TEXT, ids=[f"{i}{k}" for i, k in TOY_TEXT])
@pytest.mark.parametrize("scheme", list(SCHEMES))
def test_compiled_ac_tabular_replays_the_plain_loop_over_gymnasium_bit_for_bit(env_id, kwargs, scheme):
    env = GymConfig(id=env_id, kwargs=kwargs, max_episode_steps=60)
    assert gym_env.tabular_model(env) is not None  # the compiled path is taken
    sch = potentials.Scheme(scheme, SCHEMES[scheme])
    algo = AcTabularConfig(lr_actor=0.5, lr_critic=0.2, gamma=0.99)
    fast, plain = ac_tabular.train(env, sch, algo, 11, 40), ac_tabular.train_reference(env, sch, algo, 11, 40)
    assert files.curve_csv_text(fast.curve) == files.curve_csv_text(plain.curve)
    assert np.array_equal(fast.params["theta"], plain.params["theta"]) and np.array_equal(fast.params["V"], plain.params["V"])
    assert fast.env_steps > 40  # more than one step per episode: the test compares real trajectories


@pytest.mark.parametrize("env_id, kwargs", TOY_TEXT, ids=[f"{i}{k}" for i, k in TOY_TEXT])
@pytest.mark.parametrize("scheme, q_init", [("none", "zero"), ("pbrs", "zero"), ("none", "potential")])
def test_compiled_soft_q_replays_the_plain_loop_over_gymnasium_bit_for_bit(env_id, kwargs, scheme, q_init):
    env = GymConfig(id=env_id, kwargs=kwargs, max_episode_steps=60)
    sch = potentials.Scheme(scheme, _pot("state", corridor.closer) if scheme == "pbrs" or q_init == "potential" else None)
    algo = SoftQConfig(q_init=q_init)
    fast, plain = soft_q.train(env, sch, algo, 5, 30), soft_q.train_reference(env, sch, algo, 5, 30)
    assert files.curve_csv_text(fast.curve) == files.curve_csv_text(plain.curve)
    assert np.array_equal(fast.params["Q"], plain.params["Q"])
    assert all(np.array_equal(fast.diagnostics[k], plain.diagnostics[k]) for k in fast.diagnostics)


def test_other_finite_envs_train_with_the_plain_loop(monkeypatch):
    env = GymConfig(id=f"{CORRIDOR}:Corridor-v0")
    assert gym_env.tabular_model(env) is None
    assert tabular.toy_text_model(gym.make("Taxi-v4", fickle_passenger=True)) is None  # draws outside its tables
    calls = []
    monkeypatch.setattr("pba_bench.trainers.ac_tabular.loop.reference_run", lambda *a, **k: calls.append(a) or "plain")
    assert ac_tabular.train(env, "none", AcTabularConfig(), 0, 3) == "plain" and calls


def test_the_plain_loop_learns_the_corridor():
    env = GymConfig(id=f"{CORRIDOR}:Corridor-v0")
    result = ac_tabular.train(env, "none", AcTabularConfig(lr_actor=0.5, lr_critic=0.2), 0, 200)
    assert result.curve["env_return"][-20:].mean() > result.curve["env_return"][:20].mean() + 5
    assert result.curve["env_return"][-20:].mean() > -12  # the optimum is -7/0.9 = -7.8 in expectation


def test_frozen_lake_exact_values_match_gymnasium():
    # gymnasium's registration notes "optimum = 0.74" (4x4, 100 steps) and "0.91" (8x8, 200 steps)
    for kwargs, horizon, within, unlimited in (({}, 100, 0.74, 0.8235294), ({"map_name": "8x8"}, 200, 0.91, 1.0)):
        model = tabular.exact_model(gym_env.tabular_model(GymConfig(id="FrozenLake-v1", kwargs=kwargs)))
        assert np.allclose(model.P.sum(axis=2), 1.0)
        assert round(exact.optimal_return_within(model.P, model.R, model.start, model.terminal, horizon), 2) == within
        assert exact.optimal_return(model.P, model.R, model.start, model.terminal) == pytest.approx(unlimited, abs=1e-6)
    with pytest.raises(ValueError, match="random"):
        tabular.exact_model(gym_env.tabular_model(GymConfig(id="Taxi-v4")))


# --- neural trainer on any Box / Discrete spaces ------------------------------------------------

F64 = AcNNConfig(lr_actor=1e-3, lr_critic=1e-3, gamma=0.99, hidden=(16, 16), dtype="float64")
NN_POTENTIALS = {  # obs-only potentials that work for either env below
    "CartPole-v1": (lambda o, i: float(o[2]), lambda o, a, i: float(a == 1) * float(o[3])),
    "Pendulum-v1": (lambda o, i: float(o[0]), lambda o, a, i: float(a[0]) * float(o[2])),
}


@pytest.mark.parametrize("env_id", list(NN_POTENTIALS))
@pytest.mark.parametrize("scheme", ["none", "pbrs", "ahead", "back"])
def test_batched_ac_nn_equals_the_plain_loop_on_discrete_and_continuous_actions(env_id, scheme):
    state, action = NN_POTENTIALS[env_id]
    sch = potentials.Scheme(scheme, None if scheme == "none" else _pot("state", state) if scheme == "pbrs"
                            else _pot("action", action))
    env = GymConfig(id=env_id, max_episode_steps=30)
    batched, plain = ac_nn.train(env, sch, F64, 4, 4), ac_nn.train_reference(env, sch, F64, 4, 4)
    assert np.array_equal(batched.curve["length"], plain.curve["length"])  # the same episode boundaries
    assert np.array_equal(batched.curve["reached_goal"], plain.curve["reached_goal"])
    for key in ("env_return", "shaped_return"):
        assert np.allclose(batched.curve[key], plain.curve[key], rtol=0, atol=1e-10), key
    if env_id == "CartPole-v1":  # the pole falls (termination) in some episodes, not in all
        assert batched.curve["reached_goal"].any()


def test_each_member_gets_its_own_info():
    # On the gridworld (no compiled twin for ac_nn) the paper's potentials read info["state"]: each
    # member of a batch, on its own trajectory, must see its own.
    env = registry.spec("puddle_jump").schema(max_episode_steps=40)
    batch = ac_nn.train_batch(env, [ac_nn.Member("back", F64, seed) for seed in (2, 3, 4)], 3)
    for seed, batched in zip((2, 3, 4), batch):
        plain = ac_nn.train_reference(env, "back", F64, seed, 3)
        assert np.allclose(batched.curve["shaped_return"], plain.curve["shaped_return"], rtol=0, atol=1e-10), seed
        assert not np.allclose(batched.curve["shaped_return"], batched.curve["env_return"])


def test_a_gym_run_does_not_depend_on_its_batch():
    env, algo = GymConfig(id="CartPole-v1", max_episode_steps=40), AcNNConfig(lr_actor=1e-3)
    state, action = NN_POTENTIALS["CartPole-v1"]
    member = ac_nn.Member(potentials.Scheme("back", _pot("action", action)), algo, 3)
    alone = ac_nn.train_batch(env, [member], 3)[0]
    others = [ac_nn.Member(potentials.Scheme(s, None if s == "none" else _pot("state", state)), algo, i)
              for i, s in enumerate(["none", "pbrs"] * 3)]
    mixed = ac_nn.train_batch(env, [*others[:2], member, *others[2:]], 3)
    assert files.curve_csv_text(alone.curve) == files.curve_csv_text(mixed[2].curve)


def test_observations_are_scaled_by_their_bounds_and_one_hot():
    from pba_bench.trainers import spaces

    encode, width = spaces.observation_encoder(gym.spaces.Box(np.array([-2.0, -np.inf, 0.0]),
                                                              np.array([2.0, np.inf, 10.0]), dtype=np.float64))
    assert width == 3
    assert np.array_equal(encode(np.array([[2.0, 7.0, 0.0], [-1.0, -3.0, 7.5]])), [[1.0, 7.0, -1.0], [-0.5, -3.0, 0.5]])
    one_hot, n = spaces.observation_encoder(gym.spaces.Discrete(3, start=1))
    assert n == 3 and np.array_equal(one_hot(np.array([3, 1])), [[0, 0, 1], [1, 0, 0]])
    head = spaces.action_head(gym.spaces.Box(-2.0, 1.0, (2,), np.float32))
    assert head.width == 4 and np.array_equal(head.env_actions(np.array([[3.0, -5.0]])), [[1.0, -2.0]])


def test_categorical_sampling_is_the_inverse_cdf():
    import torch

    head = ac_nn.action_head(gym.spaces.Discrete(3))
    logits = torch.log(torch.tensor([[0.2, 0.5, 0.3]] * 4, dtype=torch.float64))
    assert ac_nn.sample(head, logits, np.array([0.0, 0.19, 0.21, 0.99])).tolist() == [0, 0, 1, 2]
    assert ac_nn.log_prob(head, logits, torch.tensor([1, 1, 1, 2])).tolist() == pytest.approx(np.log([0.5] * 3 + [0.3]))


# --- convergence --------------------------------------------------------------------------------

def test_sustained_mean_rule_by_hand():
    r = np.array([0, 1, 1, 0, 1, 1, 1, 0], dtype=float)
    # n = 2..8: trailing-2 means .5 1 .5 .5 1 1 .5; means from the window's start to the end
    # 5/8 5/7 4/6 3/5 3/4 2/3 1/2
    assert gym_env.episodes_to_sustained_mean(r, 2, 0.7) == 3
    assert gym_env.episodes_to_sustained_mean(r, 2, 0.72) == 6  # n = 3's tail mean 5/7 falls short
    assert gym_env.episodes_to_sustained_mean(r, 2, 0.8) is None  # n = 6's tail mean is 3/4
    assert gym_env.episodes_to_sustained_mean(r, 9, 0.0) is None  # fewer episodes than the window


PENDULUM = ["env=gym", "env.id=Pendulum-v1", "algo=ac_nn", "scheme=none", "episodes=1", "env.max_episode_steps=5"]


def test_an_env_without_threshold_reports_converged_null(tmp_path):
    summary = runner.run(compose(PENDULUM), tmp_path / "a")  # Pendulum-v1 registers no threshold
    assert summary["converged"] is None and "env.reward_threshold" in summary["converge_note"]
    with_threshold = runner.run(compose([*PENDULUM, "env.reward_threshold=-1e9"]), tmp_path / "b")
    assert with_threshold["converged"] is False  # one episode is shorter than the window


# --- one-line errors before any work ----------------------------------------------------------

BAD = [
    (["env=gym"], "env.id=None is not allowed"),
    (["env=gym", "env.id=CartPol-v1"], "Did you mean: `CartPole`"),
    (["env=gym", "env.id=no_such_module:Foo-v0"], "module no_such_module cannot be imported"),
    (["env=gym", "env.id=CartPole-v1", "+env.kwargs.wind=3"], "env.kwargs={'wind': 3} is not allowed"),
    (["env=gym", "env.id=CliffWalking-v1"], "CliffWalking-v1 has no time limit of its own"),
    (["env=gym", "env.id=CartPole-v1"], "algo=ac_tabular is not allowed: env=gym env.id=CartPole-v1 has observations "
     "Box(4,) and actions Discrete; algo=ac_tabular trains on Discrete observations and Discrete actions"),
    (["env=gym", "env.id=Blackjack-v1", "env.max_episode_steps=10", "algo=ac_nn"], "has observations Tuple"),
    (["env=mountain_car", "algo=soft_q"], "algo=soft_q is not allowed: env=mountain_car has observations Box(2,)"),
    (["env=gym", "env.id=CartPole-v1", "algo=ac_nn", "scheme=pbrs"],
     "scheme.state_potential=None is not allowed: scheme=pbrs needs a state potential (obs, info) -> float and "
     "env=gym has none built in"),
    (["env=gym", "env.id=FrozenLake-v1", "scheme=back", "scheme.lookback_start=start_up", *CORRIDOR_POTENTIALS],
     "scheme.lookback_start=start_up is not allowed: zero for env=gym env.id=FrozenLake-v1"),
    (["env=gym", "env.id=FrozenLake-v1", "experiment=exact"], "env=gym is not allowed: one of ['puddle_jump']"),
]


@pytest.mark.parametrize("overrides, message", BAD, ids=[" ".join(o) for o, _ in BAD])
def test_bad_env_input_is_one_line(overrides, message):
    with pytest.raises(ConfigError) as err:
        build.check(compose(overrides))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_a_users_module_in_the_working_folder_runs(tmp_path):
    # the console script, as a user types it (python -m would put the folder on sys.path by itself)
    (tmp_path / "my_env.py").write_text(Path(corridor.__file__).read_text().replace("Corridor-v0", "MyCorridor-v0"))
    proc = subprocess.run([str(Path(sys.executable).parent / "pba-bench"), "env=gym", "env.id=my_env:MyCorridor-v0",
                           "algo=ac_tabular", "scheme=pbrs", "scheme.state_potential=my_env:closer", "episodes=3",
                           "hydra.run.dir=run"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert json.loads((tmp_path / "run/summary.json").read_text())["episodes"] == 3


def test_mountain_car_with_another_action_cost_is_the_twins_reward():
    from pba_bench.envs import mountain_car

    env = mountain_car.make(mountain_car.MountainCarConfig(action_cost=1.0))
    env.reset(seed=0)
    _, reward, terminated, _, _ = env.step(np.array([0.5], dtype=np.float32))
    assert not terminated and reward == -0.25  # 100 * reached - cost * a**2, as BatchedMountainCar computes it
