"""Batched neural AC-PBA: equals the plain gymnasium loop, is batch-independent, Adam is Adam."""

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from pba_bench import files, metrics
from pba_bench.config import AcNNConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.errors import BatchMismatchError
from pba_bench.trainers import ac_nn

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
import ac_nn_torch  # noqa: E402  (the benchmark's torch baseline, beside scripts/bench.py)

ENV = MountainCarConfig()
SHORT = MountainCarConfig(max_episode_steps=150)  # the same checks in seconds (the default run)
F64 = AcNNConfig(dtype="float64", hidden=(64, 64))


@pytest.mark.parametrize("env, scheme, seed, episodes", [
    pytest.param(ENV, "back", 3, 4, marks=pytest.mark.slow), pytest.param(ENV, "ahead", 3, 3, marks=pytest.mark.slow),
    pytest.param(ENV, "pbrs", 1, 2, marks=pytest.mark.slow), pytest.param(ENV, "none", 2, 2, marks=pytest.mark.slow),
    (SHORT, "back", 3, 3), (SHORT, "ahead", 3, 2), (SHORT, "pbrs", 1, 2), (SHORT, "none", 2, 2)],
    ids=lambda v: f"{v.max_episode_steps}steps" if isinstance(v, MountainCarConfig) else None)
def test_batched_trainer_equals_plain_gymnasium_loop(env, scheme, seed, episodes):
    batched = ac_nn.train(env, scheme, F64, seed, episodes)
    plain = ac_nn.train_reference(env, scheme, F64, seed, episodes)
    assert np.array_equal(batched.curve["length"], plain.curve["length"])  # identical episode boundaries
    assert np.array_equal(batched.curve["reached_goal"], plain.curve["reached_goal"])
    assert batched.env_steps >= 2 * env.max_episode_steps - 2
    for key in ("env_return", "shaped_return", "max_position", "mean_abs_action"):
        assert np.allclose(batched.curve[key], plain.curve[key], rtol=0, atol=1e-12), key
    assert batched.diagnostics.keys() == plain.diagnostics.keys()
    for key in batched.diagnostics:  # fused vs torch autograd: sums in other orders, float64
        assert np.allclose(batched.diagnostics[key], plain.diagnostics[key], rtol=1e-8, atol=1e-10), key
    if scheme == "back" and env is ENV:  # seed 3 ends episodes both ways: at the goal and at the time limit
        assert batched.curve["reached_goal"].any() and 999 in batched.curve["length"]


AUTHORS = AcNNConfig(dtype="float64", actor_hidden=(40, 40), critic_hidden=(400, 400), activation="elu",
                     init="glorot_zero_bias", input_scaling="standardize", truncation="terminal",
                     log_prob="clipped_density", lookback_addback=True, adam="tf", critic_loss="squared")


@pytest.mark.parametrize("scheme", ["back", "ahead"])
def test_batched_trainer_equals_plain_loop_with_every_option_of_the_authors_code(scheme):
    """All of algo=ac_nn's options switched to the notebook's values at once: the fused trajectories
    still equal the plain torch loop (150-step episodes, so truncation=terminal ends every one)."""
    batched = ac_nn.train(SHORT, scheme, AUTHORS, 4, 3)
    plain = ac_nn.train_reference(SHORT, scheme, AUTHORS, 4, 3)
    assert np.array_equal(batched.curve["length"], plain.curve["length"])
    for key in ("env_return", "shaped_return", "max_position", "mean_abs_action"):
        assert np.allclose(batched.curve[key], plain.curve[key], rtol=0, atol=1e-12), key
    default = ac_nn.train(SHORT, scheme, F64, 4, 3)
    assert not np.allclose(batched.curve["env_return"], default.curve["env_return"])  # the options act


def test_each_option_changes_the_run_and_the_defaults_change_nothing():
    """Each option alone, from the defaults, moves a float32 run; spelling out every default does not."""
    algo = AcNNConfig()
    base = files.curve_csv_text(ac_nn.train(SHORT, "back", algo, 2, 2).curve)
    spelled = AcNNConfig(actor_hidden=(64, 64), critic_hidden=(64, 64), activation="tanh", init="torch_default",
                         input_scaling="env", truncation="bootstrap", log_prob="unclipped", lookback_addback=False,
                         adam="torch", critic_loss="half_squared")
    assert files.curve_csv_text(ac_nn.train(SHORT, "back", spelled, 2, 2).curve) == base
    for change in (dict(actor_hidden=(40, 40)), dict(critic_hidden=(32,)), dict(activation="elu"),
                   dict(activation="relu"), dict(init="glorot_zero_bias"), dict(input_scaling="standardize"),
                   dict(log_prob="clipped_density"), dict(lookback_addback=True), dict(adam="tf"),
                   dict(critic_loss="squared")):
        other = ac_nn.train(SHORT, "back", dataclasses.replace(algo, **change), 2, 2)
        assert files.curve_csv_text(other.curve) != base, change
    # truncation=terminal changes only the TD target at the time limit: every 150-step episode ends there
    cut = ac_nn.train(SHORT, "back", dataclasses.replace(algo, truncation="terminal"), 2, 2)
    assert not cut.curve["reached_goal"].any() and files.curve_csv_text(cut.curve) != base


def test_standardize_fits_the_notebooks_scaler_from_the_runs_seed():
    """input_scaling=standardize: mean and population std of 10,000 uniform draws of the box, per seed;
    for mountain car's box about (-0.3, 0) and (0.520, 0.0404), as the issue computed from the notebook."""
    import gymnasium
    space = gymnasium.spaces.Box(np.array([-1.2, -0.07]), np.array([0.6, 0.07]), dtype=np.float64)
    mean, std = ac_nn.standardizer(space, 0)
    draws = np.random.default_rng([0, 2]).uniform(space.low, space.high, (10_000, 2))
    assert np.array_equal(mean, draws.mean(0)) and np.array_equal(std, draws.std(0))
    assert np.allclose(mean, [-0.3, 0.0], atol=[0.02, 0.002]) and np.allclose(std, [0.520, 0.0404], rtol=0.02)
    assert not np.array_equal(ac_nn.standardizer(space, 1)[0], mean)


@pytest.mark.parametrize("env, copies", [pytest.param(ENV, 10, marks=pytest.mark.slow), (SHORT, 2)],
                         ids=["40_agents_999steps", "8_agents_150steps"])
def test_a_run_does_not_depend_on_its_batch(env, copies):
    algo = AcNNConfig()
    alone = ac_nn.train(env, "back", algo, 3, 2)
    others = [ac_nn.Member(s, AcNNConfig(lr_actor=1e-4) if i % 3 == 0 else algo, i)
              for i, s in enumerate(["none", "pbrs", "ahead", "back"] * copies)]
    others[5] = ac_nn.Member("back", algo, 3)
    batch = ac_nn.train_batch(env, others, 2)
    assert len(batch) == 4 * copies
    assert files.curve_csv_text(alone.curve) == files.curve_csv_text(batch[5].curve)


def test_a_run_with_options_does_not_depend_on_its_batch():
    """Members that differ in every per-run option train in one batch, each as it would alone."""
    opts = [dict(), dict(adam="tf", critic_loss="squared"), dict(lookback_addback=True, log_prob="clipped_density"),
            dict(input_scaling="standardize", truncation="terminal", init="glorot_zero_bias")]
    members = [ac_nn.Member("back", AcNNConfig(**o), i) for i, o in enumerate(opts)]
    batch = ac_nn.train_batch(SHORT, members, 2)
    for member, together in zip(members, batch):
        alone = ac_nn.train_batch(SHORT, [member], 2)[0]
        assert files.curve_csv_text(alone.curve) == files.curve_csv_text(together.curve), member.algo
        assert np.array_equal(alone.params["critic"], together.params["critic"])


def test_members_of_one_batch_share_the_networks_shape():
    with pytest.raises(BatchMismatchError, match="algo.critic_hidden"):
        ac_nn.train_batch(SHORT, [ac_nn.Member("back", AcNNConfig(), 0),
                                  ac_nn.Member("back", AcNNConfig(critic_hidden=(400, 400)), 1)], 1)
    with pytest.raises(BatchMismatchError, match="algo.activation"):
        ac_nn.train_batch(SHORT, [ac_nn.Member("back", AcNNConfig(), 0),
                                  ac_nn.Member("back", AcNNConfig(activation="elu"), 1)], 1)
    same = [ac_nn.Member("back", AcNNConfig(hidden=(64, 64)), 0),
            ac_nn.Member("back", AcNNConfig(hidden=(8,), actor_hidden=(64, 64), critic_hidden=(64, 64)), 1)]
    assert len(ac_nn.train_batch(SHORT, same, 1)) == 2  # the same layer sizes, spelled two ways


def test_torch_baselines_masked_adam_matches_torch_adam_and_freezes_inactive_agents():
    """The benchmark's baseline (the torch batched trainer) is still Adam."""
    torch.manual_seed(0)
    pairs = [ac_nn.init_networks(s, [8], "float64") for s in (0, 1)]
    params = ac_nn_torch.StackedParams(pairs, torch.float64)
    adam = ac_nn_torch.MaskedAdam(params, torch.full_like(params.flat, 1e-2))
    policy, value = ac_nn.init_networks(0, [8], "float64")
    reference = torch.optim.Adam([*policy.parameters(), *value.parameters()], lr=1e-2)
    x = torch.randn(5, 1, 2, dtype=torch.float64)
    frozen = params.flat[params.agent_of == 1].clone()
    for step in range(5):
        params.zero_grad()
        out = params.forward("policy", x.transpose(0, 1).expand(2, 5, 2)).sum() + \
            params.forward("value", x.transpose(0, 1).expand(2, 5, 2)).pow(2).sum()
        out.backward()
        adam.step(np.array([True, False]))
        reference.zero_grad()
        (policy(x[:, 0]).sum() + value(x[:, 0]).pow(2).sum()).backward()
        reference.step()
    mine = params.flat[params.agent_of == 0]
    theirs = torch.cat([t for m in (policy, value) for lin in m if isinstance(lin, torch.nn.Linear)
                        for t in (lin.weight.detach().T.reshape(-1), lin.bias.detach())])
    assert torch.allclose(mine, theirs, rtol=0, atol=1e-12)
    assert torch.equal(params.flat[params.agent_of == 1], frozen)


def test_diverging_member_is_marked_and_the_others_go_on():
    members = [ac_nn.Member("none", AcNNConfig(lr_critic=1e38, lr_actor=1e38), 0), ac_nn.Member("back", AcNNConfig(), 1)]
    diverged, fine = ac_nn.train_batch(ENV, members, 2)
    assert diverged.status == "diverged" and len(diverged.curve["length"]) < 2
    assert fine.status == "ok" and len(fine.curve["length"]) == 2


def test_curve_has_the_mountain_car_columns():
    result = ac_nn.train(ENV, "none", AcNNConfig(), 0, 1)
    assert list(result.curve) == ["env_return", "shaped_return", "length", "reached_goal", "max_position",
                                  "mean_abs_action"]
    assert 0.0 <= result.curve["mean_abs_action"][0] <= 1.0 and -1.2 <= result.curve["max_position"][0] <= 0.6


def test_convergence_by_successes():
    reached = np.array([0, 1, 1, 1, 0, 1, 1, 1, 1, 1], bool)
    assert metrics.episodes_to_converge_by_successes(reached, 5, 4) == 6  # windows ending at 6..10 hold 4+
    assert metrics.episodes_to_converge_by_successes(reached, 10, 8) == 10  # exactly 8 of 10
    assert metrics.episodes_to_converge_by_successes(reached, 10, 9) is None
    assert metrics.episodes_to_converge_by_successes(reached[:3], 5, 1) is None
