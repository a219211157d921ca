"""Batched neural AC-PBA: equals the plain gymnasium loop, is batch-independent, Adam is Adam."""

import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from pba_bench import files, metrics
from pba_bench.config import AcNNConfig
from pba_bench.envs.mountain_car import MountainCarConfig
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
