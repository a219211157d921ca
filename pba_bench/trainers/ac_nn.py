"""Neural AC-PBA (Algorithm AC-PBA with MLPs), many independent agents trained in lockstep, on any env
with Box or Discrete observations and actions (``pba_bench.trainers.spaces``).

Each agent (member) is one run: its own seed, scheme and learning rates. The policy MLP emits a
diagonal Gaussian (Box actions: means, then standard deviations via softplus + 1e-5) or the
logits of a categorical (Discrete actions); the critic is an MLP too; both tanh, PyTorch's
default init under the member's seed. One update per env step, with AC-PBA's step order, TD error
and actor targets from ``shaping.shaped_td`` (look-ahead draws a' before the update and adds
phi(s,a) back; time-limit truncation bootstraps; terminal potentials and V are 0). The critic
ascends delta * grad V (the paper's minus sign is a typo). A Gaussian sample is clipped to the
bounds for the env; the log-prob uses the unclipped sample, potentials the clipped action (what
the env runs, and what a shaping wrapper sees).

Batching: every agent's parameters (policy, then value) are one row of a (N, P) tensor, viewed
per layer; forward passes are ``baddbmm`` over the agent axis, and Adam is applied elementwise
with per-agent learning rates and step counts, so agents stay exactly independent and a
finished or diverged agent is simply masked out. The agents step their env's compiled twin if
its spec has one (mountain car), else one gymnasium env each (``pba_bench.envs.vector``), and
each agent's potentials get its own info dict. The seed fixes the initial networks
(``torch.manual_seed``), the env (``reset(seed=seed)``, then ``reset()``) and the action noise
(``default_rng([seed, 1])``: standard normals, or one uniform per categorical draw), identically
for every scheme.

``train_reference`` is the plain single-agent loop over ``gymnasium.make`` with ``nn.Module``s and
``torch.optim.Adam``: the oracle the batched trainer is tested against.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np
import torch
from torch import nn

from pba_bench import potentials, shaping
from pba_bench.config import AcNNConfig
from pba_bench.envs import registry
from pba_bench.envs.vector import GymBatch
from pba_bench.errors import BatchMismatchError
from pba_bench.trainers.result import CURVE_COLUMNS, RunResult, curve_arrays, empty_curve
from pba_bench.trainers.spaces import ActionHead, action_head, observation_encoder

NOISE_BLOCK = 1024
SIGMA_FLOOR = 1e-5
DTYPES = {"float32": torch.float32, "float64": torch.float64}
SHARED_ALGO_KEYS = ("hidden", "dtype")  # one stacked network layout and precision per batch


@dataclass(frozen=True)
class Member:
    """One run inside a batch (``scheme``: a ``potentials.Scheme``, or a name for the paper's potential)."""

    scheme: potentials.Scheme | str
    algo: AcNNConfig
    seed: int


def _potential_groups(schemes: list[potentials.Scheme], kind: str) -> list[tuple[potentials.Potential, np.ndarray]]:
    """(potential, the agents using it) for every distinct potential of ``kind`` among the members."""
    groups: dict[potentials.Potential, list[int]] = {}
    for i, scheme in enumerate(schemes):
        if scheme.potential is not None and scheme.potential.kind == kind:
            groups.setdefault(scheme.potential, []).append(i)
    return [(pot, np.array(idx)) for pot, idx in groups.items()]


def _evaluate(groups, where: np.ndarray, obs: np.ndarray, actions: np.ndarray | None,
              infos: list[dict] | None) -> np.ndarray:
    """Each agent's potential at its (obs[, action], info) where ``where`` holds, 0 elsewhere (float64).

    ``infos`` None means every info is {} (a compiled twin): then one (vectorized) call per
    potential; otherwise one call per agent with its own info. Potentials are never evaluated at
    a terminal state (the caller masks it out): they are 0 there.
    """
    out = np.zeros(len(obs))
    for pot, idx in groups:
        idx = idx[where[idx]]
        if not idx.size:
            continue
        if infos is None:
            out[idx] = pot.many(obs[idx], None if actions is None else actions[idx], {})
        else:
            out[idx] = [pot(obs[i], infos[i], None if actions is None else actions[i]) for i in idx]
    return out


def _mlp(sizes: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.Tanh())
    return nn.Sequential(*layers)


def init_networks(seed: int, hidden: list[int], dtype: str, obs_width: int = 2,
                  head_width: int = 2) -> tuple[nn.Sequential, nn.Sequential]:
    """(policy, value) MLPs with PyTorch's default init under ``torch.manual_seed(seed)``: the policy
    maps ``obs_width`` inputs to ``head_width`` outputs, the value to one (defaults: mountain car)."""
    with torch.random.fork_rng():
        torch.manual_seed(seed)
        policy = _mlp([obs_width, *hidden, head_width])
        value = _mlp([obs_width, *hidden, 1])
    return policy.to(DTYPES[dtype]), value.to(DTYPES[dtype])


def _noise_block(rng: np.random.Generator, head: ActionHead) -> np.ndarray:
    """The next ``NOISE_BLOCK`` draws of one agent: rows of n standard normals, or uniforms."""
    if head.kind == "categorical":
        return rng.random(NOISE_BLOCK)
    return rng.standard_normal((NOISE_BLOCK, head.n))


class Noise:
    """Per-agent action noise from ``default_rng([seed, 1])``, drawn in blocks (the same stream as
    one draw at a time): a row of n standard normals per Gaussian sample, one uniform per categorical."""

    def __init__(self, seeds: list[int], head: ActionHead):
        self.head = head
        self.rngs = [np.random.default_rng([int(s), 1]) for s in seeds]
        self.buf = np.stack([_noise_block(r, head) for r in self.rngs])
        self.ptr = np.zeros(len(seeds), dtype=np.int64)

    def draw(self, agents: np.ndarray) -> np.ndarray:
        """One draw for each agent index in ``agents`` (an empty or any-order index array)."""
        for i in agents[self.ptr[agents] >= NOISE_BLOCK]:
            self.buf[i] = _noise_block(self.rngs[i], self.head)
            self.ptr[i] = 0
        out = self.buf[agents, self.ptr[agents]]
        self.ptr[agents] += 1
        return out


class StackedParams:
    """The parameters of N (policy, value) pairs in one flat storage, layer by layer.

    Each layer's (N, in, out) weight and (N, 1, out) bias is a leaf tensor that is a view of
    ``flat``, so autograd writes per-layer gradients while Adam updates ``flat`` in one go.
    """

    def __init__(self, pairs: list[tuple[nn.Sequential, nn.Sequential]], dtype: torch.dtype):
        n = len(pairs)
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
                x = torch.tanh(x)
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


def log_prob(head: ActionHead, out: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
    """log pi(action) per row of policy outputs ``out`` (k, width): a diagonal Gaussian's, summed over
    its dimensions, or a categorical's."""
    if head.kind == "categorical":
        return torch.log_softmax(out, dim=-1).gather(-1, action[..., None])[..., 0]
    mean, std = out[..., :head.n], nn.functional.softplus(out[..., head.n:]) + SIGMA_FLOOR
    return torch.distributions.Normal(mean, std, validate_args=False).log_prob(action).sum(-1)


def sample(head: ActionHead, out: torch.Tensor, noise: np.ndarray) -> torch.Tensor:
    """Policy samples for rows of outputs ``out`` (k, width) with their noise draws: mean + std * eps
    (k, n), or the categorical's inverse CDF at uniforms (k,) (the first action whose cumulative
    probability exceeds the draw)."""
    out = out.detach()
    if head.kind == "categorical":
        cum = torch.cumsum(torch.softmax(out, dim=-1), dim=-1)
        u = torch.from_numpy(np.asarray(noise, np.float64)).to(out.dtype)
        return (cum[..., :-1] <= u[..., None]).sum(-1)
    mean, std = out[..., :head.n], nn.functional.softplus(out[..., head.n:]) + SIGMA_FLOOR
    return mean + std * torch.from_numpy(np.asarray(noise)).to(out.dtype)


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


def _env_batch(env, seeds: list[int], head: ActionHead):
    env_spec = registry.spec(env.name)
    if env_spec.batched_twin is not None:
        return env_spec.batched_twin(env, seeds)
    return GymBatch(lambda: env_spec.make(env), seeds, head.for_env)


def _layout(env):
    """(encode, obs width, action head) of an env config's spaces."""
    obs_space, act_space = registry.spaces(env)
    encode, width = observation_encoder(obs_space, registry.spec(env.name).scale_observation)
    return encode, width, action_head(act_space)


def train_batch(env, members: list[Member], episodes: int,
                on_progress: Callable[[int], None] | None = None) -> list[RunResult]:
    """Train every member for ``episodes`` episodes in lockstep; one ``RunResult`` per member.

    Members share ``hidden`` and ``dtype`` (``BatchMismatchError`` naming the key otherwise); each
    has its own seed, scheme, learning rates and gamma. A member whose TD error, log-prob or
    parameters turn non-finite stops with status ``diverged``.
    """
    n = len(members)
    algo0 = members[0].algo
    for key in SHARED_ALGO_KEYS:
        values = [getattr(m.algo, key) for m in members]
        values = [tuple(v) if isinstance(v, list) else v for v in values]  # hidden: list or tuple
        if any(v != values[0] for v in values):
            raise BatchMismatchError(f"algo.{key}: members of one batch share the networks' shape and dtype, "
                                     f"but they have {sorted(set(map(str, values)))}")
    dtype = DTYPES[algo0.dtype]
    encode, obs_width, head = _layout(env)
    params = StackedParams([init_networks(m.seed, list(algo0.hidden), algo0.dtype, obs_width, head.width)
                            for m in members], dtype)
    lr_actor = torch.tensor([m.algo.lr_actor for m in members], dtype=dtype)
    lr_critic = torch.tensor([m.algo.lr_critic for m in members], dtype=dtype)
    lr = torch.where(params.is_policy, lr_actor[params.agent_of], lr_critic[params.agent_of])
    adam = MaskedAdam(params, lr)
    gamma = torch.tensor([m.algo.gamma for m in members], dtype=dtype)
    schemes = [potentials.as_scheme(m.scheme, env) for m in members]
    codes = np.array([shaping.scheme_id(sc.name) for sc in schemes])
    state_groups, action_groups = _potential_groups(schemes, "state"), _potential_groups(schemes, "action")
    ahead = codes == shaping.AHEAD
    envs = _env_batch(env, [m.seed for m in members], head)
    stats = registry.spec(env.name).episode_stats(n)
    noise = Noise([m.seed for m in members], head)
    everyone = np.arange(n)

    active = np.ones(n, dtype=bool)
    status = ["ok"] * n
    done_episodes = np.zeros(n, dtype=np.int64)
    curves = [empty_curve(CURVE_COLUMNS + stats.columns) for _ in members]
    ep_ret, ep_shaped = np.zeros(n), np.zeros(n)
    envs.reset(everyone)
    obs = envs.observe()
    x = encode(obs)
    # The policy at the current state, with its graph: used to sample a_t now and, with the same
    # parameters, for a_t's log-prob in the update (no update happens in between).
    out = _policy_out(params, x, dtype)
    action = _sample(head, out, noise, everyone)
    phi_prev = torch.zeros(n, dtype=dtype)
    reported = 0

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
        seen_action = head.for_potentials(env_action)
        seen_next = head.for_potentials(head.env_actions(next_action.numpy()))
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
        bad = active & ~torch.isfinite(per_agent.detach()).numpy()
        for i in np.flatnonzero(bad):
            status[i] = "diverged"
        active &= ~bad
        live = torch.from_numpy(active)
        loss = -torch.where(live, per_agent, torch.zeros_like(per_agent)).sum()
        params.zero_grad()
        loss.backward()
        adam.step(active)

        ep_ret += np.where(active, reward, 0.0)
        ep_shaped += np.where(active, shaped.detach().numpy(), 0.0)
        stats.step(obs2, env_action, active)
        ended = np.flatnonzero(active & (term | trunc))
        for i in ended:
            c = curves[i]
            length = int(envs.elapsed[i])
            for column, value in zip(c, (ep_ret[i], ep_shaped[i], length, bool(term[i]), *stats.end(i, length))):
                c[column].append(value)
            ep_ret[i] = ep_shaped[i] = 0.0
            done_episodes[i] += 1
            if done_episodes[i] >= episodes:
                active[i] = False
            else:
                envs.reset([i])
        restarted = np.zeros(n, dtype=bool)
        restarted[ended] = active[ended]
        obs = envs.observe()
        x = encode(obs)
        post = active & (~ahead | restarted)
        out = _policy_out(params, x, dtype)  # after the update: a_{t+1} and its log-prob
        fresh_action = _sample(head, out, noise, np.flatnonzero(post))
        mask = torch.from_numpy(post) if head.kind == "categorical" else torch.from_numpy(post)[:, None]
        action = torch.where(mask, fresh_action, next_action)
        phi_prev = t(np.where(restarted, 0.0, phi_sa))
        if on_progress is not None and int(done_episodes.min()) > reported:
            reported = int(done_episodes.min())
            on_progress(reported)

    if hasattr(envs, "close"):
        envs.close()
    results = []
    for i, c in enumerate(curves):
        curve = curve_arrays(c)
        results.append(RunResult(curve=curve, env_steps=int(curve["length"].sum()), status=status[i],
                                 params={"flat": params.flat[params.agent_of == i].clone()}))
    return results


def train(env, scheme: potentials.Scheme | str, algo: AcNNConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None) -> RunResult:
    """One run: the batched trainer with a batch of one."""
    return train_batch(env, [Member(scheme, algo, seed)], episodes, on_progress)[0]


def train_reference(env, scheme: potentials.Scheme | str, algo: AcNNConfig, seed: int,
                    episodes: int, on_step: Callable[[dict], None] | None = None) -> RunResult:
    """The plain single-agent loop: the env's ``gymnasium.make``, ``nn.Module``s, ``torch.optim.Adam``. The oracle.

    Potentials are called one state at a time (never the vectorized path). ``on_step(step)`` gets
    a dict per step: obs, info, action (the one the env ran), reward, next_obs, next_info,
    terminated, truncated, shaped_reward (r + F).
    """
    scheme = potentials.as_scheme(scheme, env)
    pot = scheme.potential
    dtype = DTYPES[algo.dtype]
    encode, obs_width, head = _layout(env)
    policy, value = init_networks(seed, list(algo.hidden), algo.dtype, obs_width, head.width)
    opt_pi = torch.optim.Adam(policy.parameters(), lr=algo.lr_actor)
    opt_v = torch.optim.Adam(value.parameters(), lr=algo.lr_critic)
    gym_env = registry.spec(env.name).make(env)
    stats = registry.spec(env.name).episode_stats(1)
    noise = np.random.default_rng([seed, 1])
    code = shaping.scheme_id(scheme.name)

    def seen(a):  # the action the env runs, as potentials see it
        return head.for_potentials(head.env_actions(np.asarray(a)[None]))[0]

    def phi(kind, o, a, info):  # this scheme's potential of one state (0 if it uses the other kind)
        if pot is None or pot.kind != kind:
            return 0.0
        return pot(o, info) if kind == "state" else pot(o, info, seen(a))

    def x_of(o):
        return torch.tensor(encode(np.asarray(o)[None])[0], dtype=dtype)

    def draw(o):
        u = noise.random() if head.kind == "categorical" else noise.standard_normal(head.n)
        with torch.no_grad():
            return sample(head, policy(x_of(o)), u)

    curve = empty_curve(CURVE_COLUMNS + stats.columns)
    obs, info = gym_env.reset(seed=seed)
    for _ in range(episodes):
        a = draw(obs)
        phi_prev, ret, shaped_ret, t = 0.0, 0.0, 0.0, 0
        while True:
            ran = head.env_actions(a.numpy()[None])[0]
            obs2, r, term, trunc, info2 = gym_env.step(head.for_env(ran))
            t += 1
            a2 = draw(obs2) if code == shaping.AHEAD and not term else torch.zeros_like(a)
            phi_s, phi_sa = phi("state", obs, None, info), phi("action", obs, a, info)
            phi_next = 0.0 if term else phi("state", obs2, None, info2)
            phi_next_sa = 0.0 if term or code != shaping.AHEAD else phi("action", obs2, a2, info2)
            x = torch.stack([x_of(obs), x_of(obs2)])
            v = value(x)[:, 0]
            logp = log_prob(head, policy(x[0]), a)
            shaped, delta, target = shaping.shaped_td.py_func(
                code, float(r), algo.gamma, float(term), phi_s, phi_next, phi_sa, phi_next_sa, phi_prev,
                v[0].detach(), v[1].detach())
            opt_pi.zero_grad()
            opt_v.zero_grad()
            (-(delta * v[0]) - target * logp).backward()
            opt_pi.step()
            opt_v.step()
            if on_step is not None:
                on_step(dict(obs=obs, info=info, action=ran, reward=r, next_obs=obs2, next_info=info2,
                             terminated=term, truncated=trunc, shaped_reward=float(shaped)))
            ret += r
            shaped_ret += float(shaped)
            stats.step(np.asarray(obs2)[None], ran[None], np.ones(1, dtype=bool))
            if term or trunc:
                break
            a = a2 if code == shaping.AHEAD else draw(obs2)
            phi_prev = phi_sa
            obs, info = obs2, info2
        for k, val in zip(curve, (ret, shaped_ret, t, bool(term), *stats.end(0, t))):
            curve[k].append(val)
        obs, info = gym_env.reset()
    gym_env.close()
    out = curve_arrays(curve)
    return RunResult(curve=out, env_steps=int(out["length"].sum()))
