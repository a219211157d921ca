"""The fused step of neural AC-PBA: for every active agent, in one compiled call, the value at s and
s', AC-PBA's TD error and actor target (``shaping.shaped_td``), the gradients of its loss through
both MLPs, and Adam with the agent's own learning rates; and, in another, the policy's samples.

Why compiled by hand: the torch batched trainer spent its time in Python and in per-op overhead
(dozens of small tensor ops per lockstep), and torch's float32 GEMM takes CPU-specific MKL paths,
so its curves differed in the 7th digit on another CPU. Here every sum runs in a fixed order, no
fastmath (so no reassociation or FMA contraction), and tanh, ELU, exp and log are this module's own,
built from +, -, *, / and exact scaling by powers of two (glibc's libm picks FMA variants by CPU
at load time). The layers, their gradients and Adam run in the parameters' dtype (float32 by
default: 8 lanes per AVX2 vector); the transcendentals and the per-agent scalars (TD error, the
policy head) in float64.

Layout: agent i's parameters are row i of a (N, P) array: the policy's layers, then the value's;
each layer its weight (in, out) row-major, then its bias. ``Net`` holds the offsets.
Agents are independent, so ``prange`` over them changes no bit.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numba
import numpy as np
from numba import prange

from pba_bench import shaping

LN2_HI = 6.93147180369123816490e-01
LN2_LO = 1.90821492927058770002e-10
INV_LN2 = 1.44269504088896338700e00
SQRT_HALF = 0.70710678118654752440
HALF_LOG_2PI = 0.91893853320467274178  # log(sqrt(2 pi)), as torch's Normal.log_prob subtracts
SIGMA_FLOOR = 1e-5
SOFTPLUS_THRESHOLD = 20.0  # torch's softplus: x itself above it
GAUSSIAN, CATEGORICAL = 0, 1
TANH, ELU, RELU = 0, 1, 2  # config.ACTIVATIONS, in order
DENSITY_FLOOR = 1e-5  # log_prob=clipped_density: log(density + 1e-5), as the authors' actor loss


# Exact powers of two for exp_'s scaling (2**-1075 rounds to 0): a table lookup, where ldexp is a
# library call that keeps a loop from vectorising.
POW2_BIAS = 1075
POW2 = np.array([math.ldexp(1.0, k) for k in range(-POW2_BIAS, 1024)])


@numba.njit(cache=True, inline="always", error_model="numpy")
def _exp_reduced(r):
    """e**r for |r| up to about ln(2)/2: the degree-13 Taylor polynomial, in Horner form."""
    s = 1.0 + r * (1.0 / 13.0)
    s = 1.0 + r * (1.0 / 12.0) * s
    s = 1.0 + r * (1.0 / 11.0) * s
    s = 1.0 + r * (1.0 / 10.0) * s
    s = 1.0 + r * (1.0 / 9.0) * s
    s = 1.0 + r * (1.0 / 8.0) * s
    s = 1.0 + r * (1.0 / 7.0) * s
    s = 1.0 + r * (1.0 / 6.0) * s
    s = 1.0 + r * (1.0 / 5.0) * s
    s = 1.0 + r * (1.0 / 4.0) * s
    s = 1.0 + r * (1.0 / 3.0) * s
    s = 1.0 + r * 0.5 * s
    return 1.0 + r * s


@numba.njit(cache=True, inline="always", error_model="numpy")
def exp_(x):
    """e**x to a few ulp: Cody-Waite reduction by ln 2, a degree-13 Taylor polynomial, exact scaling.
    Above 709 it returns inf (e**709.78 is the largest double; nothing here gets near)."""
    if x != x:
        return x
    if x > 709.0:
        return math.inf
    if x < -745.0:
        return 0.0
    t = x * INV_LN2 + 0.5
    k = int(t)  # toward zero, then down: floor without a library call
    if k > t:
        k -= 1
    r = (x - k * LN2_HI) - k * LN2_LO
    return _exp_reduced(r) * POW2[k + POW2_BIAS]


@numba.njit(cache=True, inline="always", error_model="numpy")
def log_(x):
    """Natural log to a few ulp: x = m 2**e with m in [sqrt(1/2), sqrt(2)), the atanh series of m."""
    if x != x or x < 0.0:
        return math.nan
    if x == 0.0:
        return -math.inf
    if x == math.inf:
        return x
    m, e = math.frexp(x)
    if m < SQRT_HALF:
        m *= 2.0
        e -= 1
    s = (m - 1.0) / (m + 1.0)
    z = s * s
    p = 1.0 / 21.0
    p = 1.0 / 19.0 + z * p
    p = 1.0 / 17.0 + z * p
    p = 1.0 / 15.0 + z * p
    p = 1.0 / 13.0 + z * p
    p = 1.0 / 11.0 + z * p
    p = 1.0 / 9.0 + z * p
    p = 1.0 / 7.0 + z * p
    p = 1.0 / 5.0 + z * p
    p = 1.0 / 3.0 + z * p
    p = 1.0 + z * p
    return e * LN2_HI + (2.0 * s * p + e * LN2_LO)


@numba.njit(cache=True, inline="always", error_model="numpy")
def _expm1_taylor(y):
    """e**y - 1 for |y| up to 1/2: the degree-18 Taylor polynomial, in Horner form (no cancellation)."""
    m = 1.0 + y * (1.0 / 18.0)
    m = 1.0 + y * (1.0 / 17.0) * m
    m = 1.0 + y * (1.0 / 16.0) * m
    m = 1.0 + y * (1.0 / 15.0) * m
    m = 1.0 + y * (1.0 / 14.0) * m
    m = 1.0 + y * (1.0 / 13.0) * m
    m = 1.0 + y * (1.0 / 12.0) * m
    m = 1.0 + y * (1.0 / 11.0) * m
    m = 1.0 + y * (1.0 / 10.0) * m
    m = 1.0 + y * (1.0 / 9.0) * m
    m = 1.0 + y * (1.0 / 8.0) * m
    m = 1.0 + y * (1.0 / 7.0) * m
    m = 1.0 + y * (1.0 / 6.0) * m
    m = 1.0 + y * (1.0 / 5.0) * m
    m = 1.0 + y * (1.0 / 4.0) * m
    m = 1.0 + y * (1.0 / 3.0) * m
    m = 1.0 + y * 0.5 * m
    return y * m


@numba.njit(cache=True, inline="always", error_model="numpy")
def _exp_nonpositive(z, k_min):
    """e**z for z <= 0 without a branch: k = round(z / ln 2) by truncation toward zero of
    z / ln 2 - 1/2, clamped to [k_min, 0] (NaN's undefined int is clamped too), then exp_'s
    reduction and 2**k from the table. z must be >= k_min ln 2 for the clamp to be exact."""
    t = z * INV_LN2 - 0.5
    k = int(t)
    k = k_min if k < k_min else k
    k = 0 if k > 0 else k
    r = (z - k * LN2_HI) - k * LN2_LO
    return _exp_reduced(r) * POW2[k + POW2_BIAS]


@numba.njit(cache=True, inline="always", error_model="numpy")
def tanh_(x):
    """tanh(x) = sign(x) t to a few ulp, with no branch, so that a loop over a layer vectorises (a
    third of a step's time went to a branchy scalar tanh). Both forms are computed and one selected:
    t = -m / (2 + m), m = expm1(-2|x|) by its Taylor series, below |x| = 1/2 (no cancellation);
    else t = (1 - u) / (1 + u), u = exp(-2|x|) (|x| clamped to 22, where t rounds to 1). NaN stays
    NaN: the clamp and the table index leave it alone."""
    a = abs(x)
    y = -2.0 * a
    m = _expm1_taylor(y)
    small = -m / (2.0 + m)
    u = _exp_nonpositive(-44.0 if y < -44.0 else y, -64)
    large = (1.0 - u) / (1.0 + u)
    t = small if a < 0.5 else large
    return t if x >= 0.0 else -t


@numba.njit(cache=True, inline="always", error_model="numpy")
def elu_(x):
    """ELU (alpha 1): x above 0, e**x - 1 at or below, to a few ulp and without a branch (as
    ``tanh_``): expm1 by its Taylor series for |x| < 1/2, else e**x - 1 (x clamped to -50, where
    e**x - 1 rounds to -1). NaN stays NaN."""
    z = -50.0 if x < -50.0 else (0.0 if x > 0.0 else x)
    small = _expm1_taylor(z)
    large = _exp_nonpositive(z, -80) - 1.0
    e = small if z > -0.5 else large
    return x if x > 0.0 else e


@numba.njit(cache=True, inline="always", error_model="numpy")
def softplus_(x):
    """torch's softplus (beta 1, threshold 20): x above the threshold, log1p(exp(x)) below."""
    if x > SOFTPLUS_THRESHOLD:
        return x
    z = exp_(x)
    w = 1.0 + z
    return z if w == 1.0 else log_(w) * z / (w - 1.0)  # log1p by Goldberg's correction


@numba.njit(cache=True, inline="always", error_model="numpy")
def softplus_grad_(x):
    """d softplus / dx as torch computes it: 1 above the threshold, e**x / (e**x + 1) below."""
    if x > SOFTPLUS_THRESHOLD:
        return 1.0
    z = exp_(x)
    return z / (z + 1.0)


@numba.njit(cache=True, inline="always", error_model="numpy")
def _forward(w, w_off, b_off, sizes, acts, act):
    """One MLP (parameters ``w``, one agent's row) at acts[0, :sizes[0]]: acts[l + 1] = f(acts[l] @ W_l
    + b_l), f the activation ``act`` (TANH, ELU or RELU), the last layer linear. Each output sums its
    terms in input order (vectorised across outputs)."""
    layers = sizes.shape[0] - 1
    for li in range(layers):
        fin, fout = sizes[li], sizes[li + 1]
        w0, b0 = w_off[li], b_off[li]
        # slices, not offsets into w: LLVM vectorises loops over a slice's own indices
        y, bias = acts[li + 1, :fout], w[b0:b0 + fout]
        for j in range(fout):
            y[j] = bias[j]
        for k in range(fin):
            xk = acts[li, k]
            row = w[w0 + k * fout:w0 + (k + 1) * fout]
            for j in range(fout):
                y[j] += xk * row[j]
        if li < layers - 1:  # one loop per activation, each vectorised
            if act == TANH:
                for j in range(fout):
                    y[j] = tanh_(y[j])
            elif act == ELU:
                for j in range(fout):
                    y[j] = elu_(y[j])
            else:
                for j in range(fout):
                    y[j] = y[j] if y[j] > 0 else 0  # torch's relu (NaN stays NaN)


@numba.njit(cache=True, inline="always", error_model="numpy")
def _backward(w, w_off, b_off, sizes, acts, act, g, spare, grad):
    """Write dL/dparams of one MLP into ``grad`` (one agent's row; each entry written once) given
    g = dL/d(output) of the MLP whose activations are ``acts`` and activation ``act`` (``spare``:
    scratch as wide as the widest layer; g is overwritten). Each activation's derivative is read
    from its output h: tanh 1 - h**2; ELU 1 above 0, h + 1 (= e**x) at or below; ReLU 1 where h > 0."""
    layers = sizes.shape[0] - 1
    for li in range(layers - 1, -1, -1):
        fin, fout = sizes[li], sizes[li + 1]
        w0, b0 = w_off[li], b_off[li]
        gl, grad_bias = g[:fout], grad[b0:b0 + fout]
        for j in range(fout):
            grad_bias[j] = gl[j]
        for k in range(fin):
            xk = acts[li, k]
            grad_row = grad[w0 + k * fout:w0 + (k + 1) * fout]
            for j in range(fout):
                grad_row[j] = xk * gl[j]
        if li > 0:
            # dL/d(input k) = sum over j of W[k, j] g[j], summed in j order; j outermost keeps the
            # fin sums independent (no add-latency chain) without changing their order
            s = spare[:fin]
            for k in range(fin):
                s[k] = 0
            for j in range(fout):
                gj = gl[j]
                column = w[w0 + j:w0 + fin * fout:fout]
                for k in range(fin):
                    s[k] += column[k] * gj
            if act == TANH:
                for k in range(fin):
                    h = acts[li, k]
                    g[k] = s[k] - s[k] * h * h  # s (1 - h**2), without a float64 literal
            elif act == ELU:
                for k in range(fin):
                    h = acts[li, k]
                    g[k] = s[k] if h > 0 else s[k] * h + s[k]  # s (h + 1)
            else:
                for k in range(fin):
                    g[k] = s[k] if acts[li, k] > 0 else s[k] - s[k]  # 0 (NaN stays NaN)


@numba.njit(cache=True, inline="always", error_model="numpy")
def _logit_max(out, n):
    """The largest of logits out[:n] (the first of equals)."""
    m = out[0]
    for j in range(1, n):
        if out[j] > m:
            m = out[j]
    return m


@numba.njit(cache=True, inline="always", error_model="numpy")
def _softmax_scale(out, n):
    """(m, total) of logits out[:n]: the largest, and sum_j e**(out[j] - m) in j order."""
    m = _logit_max(out, n)
    total = 0.0
    for j in range(n):
        total += exp_(out[j] - m)
    return m, total


@numba.njit(cache=True, inline="always", error_model="numpy")
def _head(out, kind, n, action, dlp, clipped, low, high):
    """log pi(action) from the policy's outputs, and d log pi / d outputs into ``dlp``; with
    ``clipped`` (Gaussian only) log(p(clip(action)) + 1e-5) instead, p the density, clipped to
    [low, high] (log_prob=clipped_density)."""
    if kind == GAUSSIAN:
        lp = 0.0
        for d in range(n):
            mu, rho = out[d], out[n + d]
            sigma = softplus_(rho) + SIGMA_FLOOR
            a = action[d]
            if clipped:
                a = low[d] if a < low[d] else (high[d] if a > high[d] else a)
            z = a - mu
            lp += -(z * z) / (2.0 * sigma * sigma) - log_(sigma) - HALF_LOG_2PI
            dlp[d] = z / (sigma * sigma)
            dlp[n + d] = (z * z / (sigma * sigma * sigma) - 1.0 / sigma) * softplus_grad_(rho)
        if clipped:  # d log(p + c) = p / (p + c) d log p
            density = exp_(lp)
            scale = density / (density + DENSITY_FLOOR)
            for j in range(2 * n):
                dlp[j] = dlp[j] * scale
            return log_(density + DENSITY_FLOOR)
        return lp
    a = int(action[0])
    # Not _softmax_scale: here the partition sum adds each e**(out[j] - m) as stored in dlp, i.e.
    # rounded to the parameters' dtype. In float32 that differs from the unrounded sum in the last
    # bits, and the committed float32 runs on discrete-action envs (outputs/suite's ac_nn rows)
    # were computed this way; test_records reruns one past the first point the two part.
    m = _logit_max(out, n)
    total = 0.0
    for j in range(n):
        dlp[j] = exp_(out[j] - m)
        total += dlp[j]
    for j in range(n):
        dlp[j] = -dlp[j] / total
    dlp[a] += 1.0
    return out[a] - m - log_(total)


@numba.njit(cache=True, inline="always", error_model="numpy")
def _head_entropy(out, kind, n):
    """The entropy (nats) of the policy with outputs ``out``: a diagonal Gaussian's sum of
    log sigma + (1 + log 2 pi) / 2, or a categorical's -sum p log p."""
    if kind == GAUSSIAN:
        h = 0.0
        for d in range(n):
            h += log_(softplus_(out[n + d]) + SIGMA_FLOOR) + 0.5 + HALF_LOG_2PI
        return h
    m, total = _softmax_scale(out, n)
    log_total = log_(total)
    h = 0.0
    for j in range(n):
        h -= exp_(out[j] - m) / total * (out[j] - m - log_total)
    return h


@numba.njit(cache=True, inline="always", error_model="numpy")
def _norm(g, lo, hi):
    """The L2 norm of g[lo:hi] in float64, summed in eight interleaved partial sums (a fixed order
    that still vectorises) and combined pairwise."""
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
    k = lo
    while k + 8 <= hi:
        a0, a1, a2, a3 = float(g[k]), float(g[k + 1]), float(g[k + 2]), float(g[k + 3])
        a4, a5, a6, a7 = float(g[k + 4]), float(g[k + 5]), float(g[k + 6]), float(g[k + 7])
        s0 += a0 * a0
        s1 += a1 * a1
        s2 += a2 * a2
        s3 += a3 * a3
        s4 += a4 * a4
        s5 += a5 * a5
        s6 += a6 * a6
        s7 += a7 * a7
        k += 8
    tail = 0.0
    while k < hi:
        a = float(g[k])
        tail += a * a
        k += 1
    return math.sqrt(((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7)) + tail)


DIAGNOSTICS = 6  # diag[i]: |delta|, V(s), policy entropy, |F|, actor and critic gradient norms


# The kernels' arguments, grouped (numba takes namedtuples of arrays and scalars as they are):
# the parameters and Adam's moments, (N, P) each; the networks' layout and the action head;
# one lockstep's transition per agent; the agents' own constants; Adam's step constants (in the
# parameters' dtype); the scratch buffers.
Params = namedtuple("Params", "p m v")
Layout = namedtuple("Layout", "n_policy pi_w pi_b pi_sizes pi_act v_w v_b v_sizes v_act kind n_act low high")
Transition = namedtuple("Transition", "x x2 action reward terminated phi_s phi_next phi_sa phi_next_sa phi_prev")
# per agent: its options too (lookback_addback, log_prob=clipped_density, adam=tf, the critic
# gradient's factor: 1 for half_squared, 2 for squared)
Agents = namedtuple("Agents", "codes gamma lr_actor lr_critic active addback clipped tf_adam critic_scale")
AdamStep = namedtuple("AdamStep", "one_minus_b1 b2 one_minus_b2 eps inv_bc1 bc2_sqrt")
Scratch = namedtuple("Scratch", "acts acts2 policy_acts cached g spare grad")


@numba.njit(cache=True, parallel=True, error_model="numpy")
def update(params, layout, step, agents, adam, scratch, shaped, diverged, diag):
    """One AC-PBA update of every active agent, in place, with each agent's options (``Agents``: the
    look-back add-back, the clipped density, TF's Adam, the critic gradient's factor); ``shaped[i]`` = r + F, ``diverged[i]`` set
    (and the update skipped) when the agent's loss term is not finite; ``diag[i]`` the update's
    diagnostics (``DIAGNOSTICS`` columns, read from what the update computed and never fed back;
    a diag of no columns skips them).
    ``scratch.policy_acts[i]`` holds the policy's activations at s when ``scratch.cached[i]``
    (``sample`` computed them with these parameters)."""
    p, m, v = params
    n_policy, pi_w, pi_b, pi_sizes, pi_act, v_w, v_b, v_sizes, v_act, kind, n_act, low, high = layout
    x, x2, action, reward, terminated, phi_s, phi_next, phi_sa, phi_next_sa, phi_prev = step
    codes, gamma, lr_actor, lr_critic, active, addback, clipped, tf_adam, critic_scale = agents
    one_minus_b1, b2, one_minus_b2, eps, inv_bc1, bc2_sqrt = adam
    acts, acts2, policy_acts, cached, g, spare, grad = scratch
    n_agents = p.shape[0]
    width = x.shape[1]
    for i in prange(n_agents):
        if not active[i]:
            continue
        for k in range(width):
            acts[i, 0, k] = x[i, k]
            acts2[i, 0, k] = x2[i, k]
        w = p[i]
        _forward(w, v_w, v_b, v_sizes, acts[i], v_act)
        v_s = acts[i, v_sizes.shape[0] - 1, 0]
        _forward(w, v_w, v_b, v_sizes, acts2[i], v_act)
        v_next = acts2[i, v_sizes.shape[0] - 1, 0]
        sh, delta, target = shaping.shaped_td(codes[i], reward[i], gamma[i], terminated[i], phi_s[i], phi_next[i],
                                              phi_sa[i], phi_next_sa[i], phi_prev[i], v_s, v_next, 0.0, addback[i])
        shaped[i] = sh
        pa = policy_acts[i]
        if not cached[i]:  # the value's activations at s' are no longer needed: acts2 takes the policy's
            pa = acts2[i]
            for k in range(width):
                pa[0, k] = x[i, k]
            _forward(w, pi_w, pi_b, pi_sizes, pa, pi_act)
        out = pa[pi_sizes.shape[0] - 1]
        lp = _head(out, kind, n_act, action[i], spare[i, 1], clipped[i], low, high)
        term = delta * v_s + target * lp
        if not (term - term == 0.0):  # nan or inf
            diverged[i] = True
            continue
        gr, mi, vi = grad[i], m[i], v[i]
        for j in range(pi_sizes[pi_sizes.shape[0] - 1]):
            g[i, j] = -target * spare[i, 1, j]
        _backward(w, pi_w, pi_b, pi_sizes, pa, pi_act, g[i], spare[i, 0], gr)
        g[i, 0] = -delta * critic_scale[i]
        _backward(w, v_w, v_b, v_sizes, acts[i], v_act, g[i], spare[i, 0], gr)
        if diag.shape[1] > 0:  # (N, 0) with diagnostics=false: nothing computed
            diag[i, 0] = abs(delta)
            diag[i, 1] = v_s
            diag[i, 2] = _head_entropy(out, kind, n_act)
            diag[i, 3] = abs(sh - reward[i])
            diag[i, 4] = _norm(gr, 0, n_policy)
            diag[i, 5] = _norm(gr, n_policy, gr.shape[0])
        if tf_adam[i]:  # TF1's ApplyAdam: alpha = lr sqrt(1 - b2**t) / (1 - b1**t), then m alpha / (sqrt(v) + eps)
            alpha_actor, alpha_critic = lr_actor[i] * (bc2_sqrt * inv_bc1), lr_critic[i] * (bc2_sqrt * inv_bc1)
            for k in range(gr.shape[0]):
                gk = gr[k]
                mk = mi[k] + (gk - mi[k]) * one_minus_b1
                vk = vi[k] + (gk * gk - vi[k]) * one_minus_b2
                mi[k] = mk
                vi[k] = vk
                alpha = alpha_actor if k < n_policy else alpha_critic
                w[k] = w[k] - (mk * alpha) / (math.sqrt(vk) + eps)
            continue
        step_actor, step_critic = lr_actor[i] * inv_bc1, lr_critic[i] * inv_bc1
        for k in range(gr.shape[0]):
            gk = gr[k]
            mk = mi[k] + one_minus_b1 * (gk - mi[k])
            vk = b2 * vi[k] + one_minus_b2 * gk * gk
            mi[k] = mk
            vi[k] = vk
            step = step_actor if k < n_policy else step_critic
            w[k] = w[k] - step * mk / (math.sqrt(vk) / bc2_sqrt + eps)


@numba.njit(cache=True, parallel=True, error_model="numpy")
def sample(p, layout, x, agents, noise, acts, out_action):
    """Policy samples for ``agents`` at encoded observations ``x``: mean + std * noise (n_act normals
    per agent) or the categorical's inverse CDF at one uniform; ``out_action[i]`` set for those
    agents, and their policy activations left in ``acts[i]``."""
    pi_w, pi_b, pi_sizes, pi_act = layout.pi_w, layout.pi_b, layout.pi_sizes, layout.pi_act
    kind, n_act = layout.kind, layout.n_act
    width = x.shape[1]
    for t in prange(agents.shape[0]):
        i = agents[t]
        for k in range(width):
            acts[i, 0, k] = x[i, k]
        _forward(p[i], pi_w, pi_b, pi_sizes, acts[i], pi_act)
        out = acts[i, pi_sizes.shape[0] - 1]
        if kind == GAUSSIAN:
            for d in range(n_act):
                out_action[i, d] = out[d] + (softplus_(out[n_act + d]) + SIGMA_FLOOR) * noise[t, d]
        else:
            m, total = _softmax_scale(out, n_act)
            c = 0.0
            a = n_act - 1
            for j in range(n_act - 1):
                c += exp_(out[j] - m) / total
                if noise[t, 0] < c:
                    a = j
                    break
            out_action[i, 0] = a
