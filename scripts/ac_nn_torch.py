"""The batched neural AC-PBA trainer as it was before the fused kernel: torch ops over an agent axis.

Kept beside ``scripts/bench.py`` as its baseline (the fused trainer is measured against it) and as
a second, independent implementation; no config reaches it, so it is not part of the package. It
shares the package's episode bookkeeping (``pba_bench.trainers.episodes.Lockstep``). Same algorithm, seeds, noise and env stepping as
``ac_nn.train_batch``; its float32 numbers differ (torch's float32 GEMM, per-op rounding, and
CPU-specific MKL paths), its float64 ones agree with the plain loop to ~1e-12.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numba
import numpy as np
import torch
from torch import nn

from pba_bench import potentials, shaping
from pba_bench.config import AcNNConfig
from pba_bench.envs import registry
from pba_bench.trainers.ac_nn import (DTYPES, Member, Noise, _env_batch, _evaluate, _layout, _potential_groups,
                                      check_shared_networks, log_prob, networks, sample)
from pba_bench.trainers.episodes import Lockstep
from pba_bench.trainers.result import RunResult
from pba_bench.trainers.spaces import ActionHead


class StackedParams:
    """The parameters of N (policy, value) pairs in one flat storage, layer by layer.

    Each layer's (N, in, out) weight and (N, 1, out) bias is a leaf tensor that is a view of
    ``flat``, so autograd writes per-layer gradients while Adam updates ``flat`` in one go.
    """

    def __init__(self, pairs: list[tuple[nn.Sequential, nn.Sequential]], dtype: torch.dtype, activation: str = "tanh"):
        n = len(pairs)
        self.activation = {"tanh": torch.tanh, "elu": nn.functional.elu, "relu": torch.relu}[activation]
        blocks = []
        for net_index in (0, 1):  # policy, then value
            linears = [[m for m in pair[net_index] if isinstance(m, nn.Linear)] for pair in pairs]
            for li in range(len(linears[0])):
                w = torch.stack([lin[li].weight.detach().T for lin in linears])  # (N, in, out)
                b = torch.stack([lin[li].bias.detach()[None, :] for lin in linears])  # (N, 1, out)
                blocks += [w, b]
        self.flat = torch.cat([blk.reshape(-1) for blk in blocks]).to(dtype)
        self.leaves, offset = [], 0
        for blk in blocks:
            leaf = self.flat[offset:offset + blk.numel()].view(blk.shape).requires_grad_(True)
            self.leaves.append(leaf)
            offset += blk.numel()
        n_policy = 2 * len([m for m in pairs[0][0] if isinstance(m, nn.Linear)])
        self.layers = {"policy": list(zip(self.leaves[0:n_policy:2], self.leaves[1:n_policy:2])),
                       "value": list(zip(self.leaves[n_policy::2], self.leaves[n_policy + 1::2]))}
        # Agent of every entry of flat, and which entries belong to the policy (for learning rates).
        self.agent_of = torch.cat([torch.arange(n).repeat_interleave(blk[0].numel()) for blk in blocks])
        self.is_policy = torch.cat([torch.full((blk.numel(),), i < n_policy) for i, blk in enumerate(blocks)])

    def forward(self, net: str, x: torch.Tensor) -> torch.Tensor:
        """x: (N, R, in) -> (N, R, out) through every agent's own MLP."""
        layers = self.layers[net]
        for li, (w, b) in enumerate(layers):
            x = torch.baddbmm(b, x, w)
            if li < len(layers) - 1:
                x = self.activation(x)
        return x

    def flat_grad(self) -> torch.Tensor:
        return torch.cat([leaf.grad.reshape(-1) for leaf in self.leaves])

    def zero_grad(self) -> None:
        for leaf in self.leaves:
            leaf.grad = None


@numba.njit(cache=True, error_model="numpy")  # no ZeroDivisionError branch: the loop vectorises
def _adam_kernel(p, g, m, v, lr, one_minus_b1, b2, one_minus_b2, eps, inv_bc1, bc2_sqrt):
    # Branch-free and in the parameters' own precision, so that LLVM vectorises it (exact IEEE
    # vector sqrt and division: the same results as scalar code); an inactive agent's lr is 0.
    for k in range(p.size):
        mk = m[k] + one_minus_b1 * (g[k] - m[k])
        vk = b2 * v[k] + one_minus_b2 * g[k] * g[k]
        m[k] = mk
        v[k] = vk
        p[k] -= (lr[k] * inv_bc1) * mk / (math.sqrt(vk) / bc2_sqrt + eps)


class MaskedAdam:
    """torch.optim.Adam's update, applied elementwise to the flat parameter storage in one compiled
    pass, with a learning rate per entry; ``step(active)`` leaves inactive agents' parameters as
    they are (torch's Adam would keep moving them on momentum, and has one lr per tensor).

    Agents only ever leave the active set, so every active agent has taken the same number of
    steps and the bias corrections are shared scalars.
    """

    def __init__(self, params: StackedParams, lr: torch.Tensor, betas=(0.9, 0.999), eps=1e-8):
        self.params, (self.b1, self.b2), self.eps = params, betas, eps
        self.lr = lr.numpy()
        self.dtype = self.lr.dtype.type
        self.m = np.zeros_like(self.lr)
        self.v = np.zeros_like(self.lr)
        self.agent_of = params.agent_of.numpy()
        self.t = 0
        self._lr_for = None
        self._lr_active = self.lr

    @torch.no_grad()
    def step(self, active: np.ndarray) -> None:
        self.t += 1
        if self._lr_for is None or not np.array_equal(self._lr_for, active):
            self._lr_for = active.copy()
            self._lr_active = np.where(active[self.agent_of], self.lr, 0).astype(self.lr.dtype)
        f = self.dtype
        _adam_kernel(self.params.flat.numpy(), self.params.flat_grad().numpy(), self.m, self.v,
                     self._lr_active, f(1 - self.b1), f(self.b2), f(1 - self.b2), f(self.eps),
                     f(1 / (1 - self.b1 ** self.t)), f(math.sqrt(1 - self.b2 ** self.t)))




def _policy_out(params: StackedParams, x: np.ndarray, dtype) -> torch.Tensor:
    """Every agent's policy outputs at encoded observations ``x`` (N, width)."""
    return params.forward("policy", torch.from_numpy(x).to(dtype)[:, None, :])[:, 0, :]


def _sample(head: ActionHead, out: torch.Tensor, noise: Noise, agents: np.ndarray) -> torch.Tensor:
    """Samples for ``agents`` (one noise draw each); 0 for the others."""
    shape = (out.shape[0],) if head.kind == "categorical" else (out.shape[0], head.n)
    result = torch.zeros(shape, dtype=torch.int64 if head.kind == "categorical" else out.dtype)
    if agents.size:
        result[agents] = sample(head, out[agents], noise.draw(agents))
    return result


def train_batch(env, members: list[Member], episodes: int,
                on_progress: Callable[[int], None] | None = None) -> list[RunResult]:
    """Train every member for ``episodes`` episodes in lockstep; one ``RunResult`` per member.

    Members share the networks' layer sizes, activation and ``dtype`` (``BatchMismatchError`` naming
    the key otherwise); each has its own seed, scheme, learning rates and gamma. Of ``algo=ac_nn``'s
    other options it runs none (the defaults): it is a speed baseline at the same architecture. A member whose TD error, log-prob or
    parameters turn non-finite stops with status ``diverged``.
    """
    n = len(members)
    algo0 = members[0].algo
    check_shared_networks([m.algo for m in members])
    unsupported = [k for k in ("input_scaling", "truncation", "log_prob", "lookback_addback", "adam", "critic_loss")
                   if any(getattr(m.algo, k) != getattr(AcNNConfig(), k) for m in members)]
    if unsupported:
        raise ValueError(f"the torch baseline runs the default algo.{unsupported[0]} only")
    dtype = DTYPES[algo0.dtype]
    encode, obs_width, head = _layout(env)
    params = StackedParams([networks(m.seed, algo0, obs_width, head.width) for m in members], dtype, algo0.activation)
    lr_actor = torch.tensor([m.algo.lr_actor for m in members], dtype=dtype)
    lr_critic = torch.tensor([m.algo.lr_critic for m in members], dtype=dtype)
    lr = torch.where(params.is_policy, lr_actor[params.agent_of], lr_critic[params.agent_of])
    adam = MaskedAdam(params, lr)
    gamma = torch.tensor([m.algo.gamma for m in members], dtype=dtype)
    schemes = [potentials.as_scheme(m.scheme, env) for m in members]
    codes = np.array([shaping.scheme_id(sc.name) for sc in schemes])
    state_groups, action_groups = _potential_groups(schemes, "state"), _potential_groups(schemes, "action")
    ahead = codes == shaping.AHEAD
    env_spec = registry.spec(env.name)
    envs = _env_batch(env, env_spec, [m.seed for m in members], head)
    book = Lockstep(n, episodes, env_spec.episode_stats(n), envs.reset)
    active = book.active
    noise = Noise([m.seed for m in members], head)
    everyone = np.arange(n)
    envs.reset(everyone)
    obs = envs.observe()
    x = encode(obs)
    # The policy at the current state, with its graph: used to sample a_t now and, with the same
    # parameters, for a_t's log-prob in the update (no update happens in between).
    out = _policy_out(params, x, dtype)
    action = _sample(head, out, noise, everyone)
    phi_prev = torch.zeros(n, dtype=dtype)

    while active.any():
        act_idx = np.flatnonzero(active)
        env_action = head.env_actions(action.numpy())
        infos = None if envs.infos is None else list(envs.infos)
        obs2, reward, term, trunc = envs.step(env_action, active)
        infos2 = None if envs.infos is None else list(envs.infos)
        x2 = encode(obs2)
        # Look-ahead: draw a' ~ pi(.|s') before the update; never at termination.
        pre = np.flatnonzero(active & ahead & ~term)
        next_action = torch.zeros_like(action)
        if pre.size:
            with torch.no_grad():
                next_action = _sample(head, _policy_out(params, x2, dtype), noise, pre)

        alive = active & ~term
        seen_action = env_action if head.kind == "categorical" else env_action.astype(np.float64)
        seen_next = head.env_actions(next_action.numpy())
        seen_next = seen_next if head.kind == "categorical" else seen_next.astype(np.float64)
        phi_s = _evaluate(state_groups, active, obs, None, infos)
        phi_next = _evaluate(state_groups, alive, obs2, None, infos2)
        phi_sa = _evaluate(action_groups, active, obs, seen_action, infos)
        phi_next_sa = _evaluate(action_groups, alive & ahead, obs2, seen_next, infos2)
        xs = torch.from_numpy(np.stack([x, x2], axis=1)).to(dtype)  # (N, 2 rows: s, s', width)
        values = params.forward("value", xs)[:, :, 0]
        logp = log_prob(head, out, action)
        t = lambda a: torch.from_numpy(np.asarray(a, np.float64)).to(dtype)  # noqa: E731
        args = (t(reward), gamma, t(term), t(phi_s), t(phi_next), t(phi_sa), t(phi_next_sa), phi_prev,
                values[:, 0].detach(), values[:, 1].detach())
        shaped = torch.zeros(n, dtype=dtype)
        delta = torch.zeros(n, dtype=dtype)
        target = torch.zeros(n, dtype=dtype)
        for code in np.unique(codes[act_idx]):
            sel = torch.from_numpy(codes == code)
            s_c, d_c, t_c = shaping.shaped_td.py_func(int(code), *args)
            shaped, delta, target = (torch.where(sel, s_c, shaped), torch.where(sel, d_c, delta),
                                     torch.where(sel, t_c, target))
        per_agent = delta * values[:, 0] + target * logp
        # A non-finite loss term marks the agent diverged; its update is never applied.
        book.diverge(active & ~torch.isfinite(per_agent.detach()).numpy(), envs.elapsed)
        live = torch.from_numpy(active)
        loss = -torch.where(live, per_agent, torch.zeros_like(per_agent)).sum()
        params.zero_grad()
        loss.backward()
        adam.step(active)

        book.accumulate(reward, shaped.detach().numpy(), obs2, env_action)
        restarted = book.end_episodes(term, trunc, envs.elapsed)
        obs = envs.observe()
        x = encode(obs)
        post = active & (~ahead | restarted)
        out = _policy_out(params, x, dtype)  # after the update: a_{t+1} and its log-prob
        fresh_action = _sample(head, out, noise, np.flatnonzero(post))
        mask = torch.from_numpy(post) if head.kind == "categorical" else torch.from_numpy(post)[:, None]
        action = torch.where(mask, fresh_action, next_action)
        phi_prev = t(np.where(restarted, 0.0, phi_sa))
        done = book.slowest_done()
        if on_progress is not None and done is not None:
            on_progress(done)

    if hasattr(envs, "close"):
        envs.close()
    return book.results(lambda i: {"flat": params.flat[params.agent_of == i].clone()})


