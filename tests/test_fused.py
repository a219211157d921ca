"""The fused kernel: its own transcendentals are accurate, one update equals torch autograd + Adam in
float64, and its bytes do not depend on the CPU numba compiles for."""

import contextlib
import io
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import torch

from pba_bench import shaping
from pba_bench.trainers import ac_nn, fused
from pba_bench.trainers.spaces import ActionHead


def ulps(a: float, b: float) -> float:
    return abs(a - b) / np.spacing(abs(b)) if b else abs(a)


@pytest.mark.parametrize("fn, ref, xs", [
    (fused.exp_, math.exp, np.r_[np.linspace(-740, 700, 3001), np.linspace(-1, 1, 2001), 0.0]),
    (fused.log_, math.log, np.r_[np.geomspace(1e-300, 1e300, 3001), np.linspace(0.5, 2, 2001)]),
    (fused.tanh_, math.tanh, np.r_[np.linspace(-25, 25, 5001), np.geomspace(1e-12, 1, 500)]),
    (fused.elu_, lambda x: x if x > 0 else math.expm1(x), np.r_[np.linspace(-60, 5, 6501), -np.geomspace(1e-12, 1, 500)]),
])
def test_own_transcendentals_are_within_a_few_ulp(fn, ref, xs):
    worst = max(ulps(fn(float(x)), ref(float(x))) for x in xs)
    assert worst <= 4, worst


def test_own_transcendentals_at_the_edges():
    assert fused.exp_(-800.0) == 0.0 and fused.exp_(800.0) == math.inf and math.isnan(fused.exp_(math.nan))
    assert fused.log_(0.0) == -math.inf and math.isnan(fused.log_(-1.0)) and fused.log_(math.inf) == math.inf
    assert fused.tanh_(30.0) == 1.0 and fused.tanh_(-30.0) == -1.0 and fused.tanh_(1e-10) == 1e-10
    assert fused.elu_(-800.0) == -1.0 and fused.elu_(1e300) == 1e300 and math.isnan(fused.elu_(math.nan))
    for x in (-30.0, -1.0, 0.0, 3.0, 19.9, 20.1, 50.0):  # torch's softplus and its gradient
        t = torch.tensor(x, dtype=torch.float64, requires_grad=True)
        y = torch.nn.functional.softplus(t)
        y.backward()
        assert ulps(fused.softplus_(x), float(y.detach())) <= 4 and ulps(fused.softplus_grad_(x), float(t.grad)) <= 4


HEADS = {"gaussian": (3, ActionHead("gaussian", 2, (2,), np.full(2, -1.0), np.full(2, 1.0), np.float32)),
         "categorical": (4, ActionHead("categorical", 3))}


# (activation, critic layers, clipped density, look-back add-back, TF's Adam, critic loss factor)
OPTIONS = {"defaults": ("tanh", None, False, False, False, 1.0),
           "authors": ("elu", [24, 12, 6], True, True, True, 2.0),  # the critic deeper and wider than the actor
           "relu": ("relu", [8], False, False, False, 1.0)}


@pytest.mark.parametrize("options", list(OPTIONS))
@pytest.mark.parametrize("head_name", list(HEADS))
@pytest.mark.parametrize("scheme", shaping.SCHEMES)
def test_one_update_equals_torch_autograd_and_adam(head_name, scheme, options):
    """Same parameters, inputs and potentials: after each of three updates every parameter of the
    fused kernel is within 1e-10 of torch's (nn.Modules, autograd, torch.optim.Adam or the plain
    loop's TfAdam), float64, with each algo.ac_nn option the kernel implements."""
    activation, critic_hidden, clipped, addback, tf_adam, critic_scale = OPTIONS[options]
    if clipped and head_name == "categorical":
        clipped = False  # a density exists for Box actions only (validation says so)
    obs_width, head = HEADS[head_name]
    n, seed, rng = 3, 11, np.random.default_rng(5)
    pairs = [ac_nn.init_networks(seed + i, [16, 8], "float64", obs_width, head.width, critic_hidden=critic_hidden,
                                 activation=activation, init="glorot_zero_bias" if tf_adam else "torch_default")
             for i in range(n)]
    nets = ac_nn.FusedNets(pairs, "float64", activation)
    p, m, v = nets.p, np.zeros_like(nets.p), np.zeros_like(nets.p)
    lr_actor, lr_critic, gamma = np.array([1e-2, 3e-3, 1e-3]), np.array([5e-3, 1e-2, 2e-3]), np.array([0.99, 0.9, 1.0])
    adam = ac_nn.TfAdam if tf_adam else torch.optim.Adam
    optimizers = [(adam(pi.parameters(), lr=lr_actor[i]), adam(val.parameters(), lr=lr_critic[i]))
                  for i, (pi, val) in enumerate(pairs)]
    codes = np.full(n, shaping.scheme_id(scheme), np.int64)
    acts, acts2 = np.zeros((n, nets.layers, nets.width)), np.zeros((n, nets.layers, nets.width))
    g, spare, grad = np.zeros((n, nets.width)), np.zeros((n, 2, nets.width)), np.zeros_like(p)
    flags = [np.full(n, flag) for flag in (addback, clipped, tf_adam)]
    for step in range(1, 4):
        x, x2 = rng.uniform(-1, 1, (n, obs_width)), rng.uniform(-1, 1, (n, obs_width))
        # Gaussian samples beyond the bounds (+-1) too, so that clipping matters
        action = 1.5 * rng.normal(size=(n, head.n)) if head.kind == "gaussian" else rng.integers(0, head.n, (n, 1)).astype(float)
        reward, term = rng.normal(size=n), np.array([False, step == 2, False])
        phis = [rng.normal(size=n) for _ in range(5)]
        shaped, diverged, diag = np.zeros(n), np.zeros(n, dtype=bool), np.zeros((n, fused.DIAGNOSTICS))
        fused.update(fused.Params(p, m, v), nets.layout(head), fused.Transition(x, x2, action, reward, term, *phis),
                     fused.Agents(codes, gamma, lr_actor, lr_critic, np.ones(n, dtype=bool), *flags,
                                  np.full(n, critic_scale)),
                     fused.AdamStep(0.1, 0.999, 0.001, 1e-8, 1 / (1 - 0.9 ** step), math.sqrt(1 - 0.999 ** step)),
                     fused.Scratch(acts, acts2, np.zeros_like(acts), np.zeros(n, dtype=bool), g, spare, grad),
                     shaped, diverged, diag)
        for i, (policy, value) in enumerate(pairs):
            xs = torch.tensor(np.stack([x[i], x2[i]]))
            vals = value(xs)[:, 0]
            a = torch.tensor(action[i] if head.kind == "gaussian" else int(action[i, 0]))
            if clipped:
                density = torch.exp(ac_nn.log_prob(head, policy(xs[0]), torch.clamp(a, -1.0, 1.0)))
                logp = torch.log(density + 1e-5)
            else:
                logp = ac_nn.log_prob(head, policy(xs[0]), a)
            sh, delta, target = shaping.shaped_td.py_func(int(codes[i]), reward[i], gamma[i], float(term[i]),
                                                          *(ph[i] for ph in phis), vals[0].detach(), vals[1].detach(),
                                                          0.0, addback)
            for opt in optimizers[i]:
                opt.zero_grad()
            (-(delta * vals[0]) * critic_scale - target * logp).backward()
            # the update's diagnostics, as torch computes them from the same step (before Adam moves anything)
            want = ac_nn.step_diagnostics(head, policy(xs[0]), delta, vals[0], sh - reward[i], policy, value)
            assert np.allclose(diag[i], want, rtol=1e-9, atol=1e-12), (step, i, diag[i], want)
            for opt in optimizers[i]:
                opt.step()
            assert abs(float(sh) - shaped[i]) < 1e-12 and not diverged[i]
            expected = ac_nn.FusedNets([(policy, value)], "float64", activation).p[0]
            assert np.abs(p[i] - expected).max() <= 1e-10, (step, i, np.abs(p[i] - expected).max())


def test_the_clipped_density_and_the_add_back_by_hand():
    """One Gaussian step worked by hand: log_prob=clipped_density is log(N(clip(a); mu, sigma) + 1e-5)
    with d/d mu = p/(p + 1e-5) (a - mu)/sigma**2; lookback_addback's actor target is delta + phi_prev/gamma."""
    out = np.array([0.3, 0.0])  # mu 0.3, sigma = softplus(0) + 1e-5 = ln 2 + 1e-5
    sigma = math.log(2) + 1e-5
    dlp = np.zeros(2)
    lp = fused._head(out, fused.GAUSSIAN, 1, np.array([2.5]), dlp, True, np.array([-1.0]), np.array([1.0]))
    density = math.exp(-(1.0 - 0.3) ** 2 / (2 * sigma ** 2)) / (sigma * math.sqrt(2 * math.pi))  # at a = 1, the bound
    assert lp == pytest.approx(math.log(density + 1e-5), rel=1e-14)
    assert dlp[0] == pytest.approx(density / (density + 1e-5) * (1.0 - 0.3) / sigma ** 2, rel=1e-12)
    unclipped = fused._head(out, fused.GAUSSIAN, 1, np.array([2.5]), dlp, False, np.array([-1.0]), np.array([1.0]))
    assert unclipped == pytest.approx(-(2.5 - 0.3) ** 2 / (2 * sigma ** 2) - math.log(sigma) - 0.5 * math.log(2 * math.pi))
    # look-back at r = -0.1, phi(s,a) = 1, phi(s_-1,a_-1) = 1, gamma = 0.99, V(s) = 0.5, V(s') = 0.25
    sh, delta, target = shaping.shaped_td.py_func(shaping.BACK, -0.1, 0.99, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.5, 0.25,
                                                  0.0, True)
    assert sh == pytest.approx(-0.1 + 1 - 1 / 0.99) and delta == pytest.approx(sh + 0.99 * 0.25 - 0.5)
    assert target == pytest.approx(-0.1 + 1 + 0.99 * 0.25 - 0.5)  # delta + 1/0.99: look-back's F replaced by phi(s,a)
    assert shaping.shaped_td.py_func(shaping.BACK, -0.1, 0.99, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.5, 0.25)[2] == delta


SCRIPT = """
import json, sys
from pba_bench import files
from pba_bench.config import AcNNConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.trainers import ac_nn
algo = AcNNConfig(lr_actor=1e-3)
members = [ac_nn.Member(s, algo, i) for i, s in enumerate(["none", "pbrs", "ahead", "back"])]
results = ac_nn.train_batch(MountainCarConfig(max_episode_steps=150), members, 3)
authors = AcNNConfig(lr_actor=1e-3, actor_hidden=(40, 40), critic_hidden=(400, 400), activation="elu",
                     init="glorot_zero_bias", input_scaling="standardize", truncation="terminal",
                     log_prob="clipped_density", lookback_addback=True, adam="tf", critic_loss="squared")
results += ac_nn.train_batch(MountainCarConfig(max_episode_steps=150),
                             [ac_nn.Member(s, authors, i) for i, s in enumerate(["ahead", "back"])], 3)
print(json.dumps([[files.curve_csv_text(r.curve), r.params["actor"].tobytes().hex() + r.params["critic"].tobytes().hex()] for r in results]))
"""


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_bytes_do_not_depend_on_the_cpu_numba_compiles_for(tmp_path):
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):  # this process: compiled for the host CPU
        exec(SCRIPT, {})
    host = json.loads(printed.getvalue().strip().splitlines()[-1])
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "NUMBA_NUM_THREADS": "2",
           "NUMBA_CPU_NAME": "generic"}  # baseline x86-64: no AVX, no FMA
    proc = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert json.loads(proc.stdout.strip().splitlines()[-1]) == host
