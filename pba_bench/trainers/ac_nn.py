"""Neural AC-PBA on continuous mountain car, many independent agents trained in lockstep.

Each agent (member) is one run: its own seed, scheme and learning rates. Gaussian policy whose
mean and standard deviation (softplus + 1e-5) come from an MLP, MLP critic; both tanh, PyTorch's
default init under the member's seed. One update per env step, with AC-PBA's step order, TD error
and actor targets from ``shaping.shaped_td`` (look-ahead draws a' before the update and adds
phi(s,a) back; time-limit truncation bootstraps; terminal potentials and V are 0). The critic
ascends delta * grad V (the paper's minus sign is a typo). The sampled action is clipped to
[-1, 1] for the env; the log-prob uses the unclipped sample, potentials the clipped action
(what the env runs, and what a shaping wrapper sees).

Batching: every agent's parameters (policy, then value) are one row of a (N, P) tensor, viewed
per layer; forward passes are ``baddbmm`` over the agent axis, and Adam is applied elementwise
with per-agent learning rates and step counts, so agents stay exactly independent and a
finished or diverged agent is simply masked out. The seed fixes the initial networks
(``torch.manual_seed``), the start states (``default_rng(seed)``, gymnasium's reset stream) and
the action noise (``default_rng([seed, 1])``), identically for every scheme.

``train_reference`` is the plain single-agent loop over ``gymnasium.make`` with ``nn.Module``s and
``torch.optim.Adam``: the oracle the batched trainer is tested against.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numba
import numpy as np
import torch
from torch import nn

from pba_bench import potentials, shaping
from pba_bench.config import AcNNConfig, MountainCarConfig
from pba_bench.envs import mountain_car as mc
from pba_bench.errors import BatchMismatchError
from pba_bench.trainers.result import MOUNTAIN_CAR_COLUMNS, RunResult, curve_arrays, empty_curve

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


def _env_action(sample: np.ndarray) -> np.ndarray:
    """The action the env runs for a policy sample: clipped to [-1, 1], float32."""
    return np.clip(np.asarray(sample, np.float64), -1.0, 1.0).astype(np.float32)


def _potential_groups(schemes: list[potentials.Scheme], kind: str) -> list[tuple[potentials.Potential, np.ndarray]]:
    """(potential, the agents using it) for every distinct potential of ``kind`` among the members."""
    groups: dict[potentials.Potential, list[int]] = {}
    for i, scheme in enumerate(schemes):
        if scheme.potential is not None and scheme.potential.kind == kind:
            groups.setdefault(scheme.potential, []).append(i)
    return [(pot, np.array(idx)) for pot, idx in groups.items()]


def _evaluate(groups, where: np.ndarray, obs: np.ndarray, actions: np.ndarray | None) -> np.ndarray:
    """Each agent's potential at its (obs[, action]) where ``where`` holds, 0 elsewhere (float64).

    Potentials are never evaluated at a terminal state (the caller masks it out): they are 0 there.
    """
    out = np.zeros(len(obs))
    for pot, idx in groups:
        idx = idx[where[idx]]
        if idx.size:
            out[idx] = pot.many(obs[idx], None if actions is None else actions[idx, None], {})  # gymnasium's info is {}
    return out


def scale_observation(obs: np.ndarray) -> np.ndarray:
    """Position [-1.2, 0.6] and velocity [-0.07, 0.07] mapped to about [-1, 1] (float64)."""
    obs = np.asarray(obs, np.float64)
    return np.stack([(obs[..., 0] + 0.3) / 0.9, obs[..., 1] / mc.MAX_SPEED], axis=-1)


def _mlp(sizes: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.Tanh())
    return nn.Sequential(*layers)


def init_networks(seed: int, hidden: list[int], dtype: str) -> tuple[nn.Sequential, nn.Sequential]:
    """(policy, value) MLPs with PyTorch's default init under ``torch.manual_seed(seed)``."""
    with torch.random.fork_rng():
        torch.manual_seed(seed)
        policy = _mlp([2, *hidden, 2])
        value = _mlp([2, *hidden, 1])
    return policy.to(DTYPES[dtype]), value.to(DTYPES[dtype])


def _log_prob(mean, std, action):
    return torch.distributions.Normal(mean, std, validate_args=False).log_prob(action)


class Noise:
    """Per-agent standard normals from ``default_rng([seed, 1])``, drawn in blocks (same stream)."""

    def __init__(self, seeds: list[int]):
        self.rngs = [np.random.default_rng([int(s), 1]) for s in seeds]
        self.buf = np.stack([r.standard_normal(NOISE_BLOCK) for r in self.rngs])
        self.ptr = np.zeros(len(seeds), dtype=np.int64)

    def draw(self, agents: np.ndarray) -> np.ndarray:
        """One draw for each agent index in ``agents`` (an empty or any-order index array)."""
        for i in agents[self.ptr[agents] >= NOISE_BLOCK]:
            self.buf[i] = self.rngs[i].standard_normal(NOISE_BLOCK)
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


def _policy_head(params: StackedParams, x: np.ndarray, dtype) -> tuple[torch.Tensor, torch.Tensor]:
    """(mean, std) of every agent's Gaussian policy at scaled observations ``x`` (N, 2)."""
    head = params.forward("policy", torch.from_numpy(x).to(dtype)[:, None, :])[:, 0, :]
    return head[:, 0], nn.functional.softplus(head[:, 1]) + SIGMA_FLOOR


def _sample(mean: torch.Tensor, std: torch.Tensor, noise: Noise, agents: np.ndarray) -> torch.Tensor:
    """a = mean + std * eps for ``agents`` (one noise draw each); 0 for the others."""
    out = torch.zeros(mean.shape[0], dtype=mean.dtype)
    if agents.size:
        eps = torch.from_numpy(noise.draw(agents)).to(mean.dtype)
        out[agents] = (mean.detach()[agents] + std.detach()[agents] * eps)
    return out


def train_batch(env: MountainCarConfig, members: list[Member], episodes: int,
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
    params = StackedParams([init_networks(m.seed, list(algo0.hidden), algo0.dtype) for m in members], dtype)
    lr_actor = torch.tensor([m.algo.lr_actor for m in members], dtype=dtype)
    lr_critic = torch.tensor([m.algo.lr_critic for m in members], dtype=dtype)
    lr = torch.where(params.is_policy, lr_actor[params.agent_of], lr_critic[params.agent_of])
    adam = MaskedAdam(params, lr)
    gamma = torch.tensor([m.algo.gamma for m in members], dtype=dtype)
    schemes = [potentials.as_scheme(m.scheme, env.name) for m in members]
    codes = np.array([shaping.scheme_id(sc.name) for sc in schemes])
    state_groups, action_groups = _potential_groups(schemes, "state"), _potential_groups(schemes, "action")
    ahead = codes == shaping.AHEAD
    cars = mc.BatchedMountainCar([m.seed for m in members], env.action_cost, env.max_episode_steps)
    noise = Noise([m.seed for m in members])
    everyone = np.arange(n)

    active = np.ones(n, dtype=bool)
    status = ["ok"] * n
    done_episodes = np.zeros(n, dtype=np.int64)
    curves = [empty_curve(MOUNTAIN_CAR_COLUMNS) for _ in members]
    ep_ret, ep_shaped, ep_max_pos, ep_abs_a = np.zeros(n), np.zeros(n), np.full(n, -np.inf), np.zeros(n)
    cars.reset(everyone)
    obs = cars.observe()
    x = scale_observation(obs)
    # The policy at the current state, with its graph: used to sample a_t now and, with the same
    # parameters, for a_t's log-prob in the update (no update happens in between).
    mean, std = _policy_head(params, x, dtype)
    action = _sample(mean, std, noise, everyone)
    phi_prev = torch.zeros(n, dtype=dtype)
    reported = 0

    while active.any():
        act_idx = np.flatnonzero(active)
        clipped = _env_action(action.detach().numpy())
        obs2, reward, term, trunc = cars.step(clipped, active)
        x2 = scale_observation(obs2)
        # Look-ahead: draw a' ~ pi(.|s') before the update; never at termination.
        pre = np.flatnonzero(active & ahead & ~term)
        next_action = torch.zeros(n, dtype=dtype)
        if pre.size:
            with torch.no_grad():
                next_action = _sample(*_policy_head(params, x2, dtype), noise, pre)

        alive = active & ~term
        phi_s = _evaluate(state_groups, active, obs, None)
        phi_next = _evaluate(state_groups, alive, obs2, None)
        phi_sa = _evaluate(action_groups, active, obs, clipped.astype(np.float64))
        phi_next_sa = _evaluate(action_groups, alive & ahead, obs2, _env_action(next_action.numpy()).astype(np.float64))
        xs = torch.from_numpy(np.stack([x, x2], axis=1)).to(dtype)  # (N, 2 rows: s, s', 2)
        values = params.forward("value", xs)[:, :, 0]
        log_prob = _log_prob(mean, std, action)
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
        per_agent = delta * values[:, 0] + target * log_prob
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
        ep_max_pos = np.where(active, np.maximum(ep_max_pos, obs2[:, 0]), ep_max_pos)
        ep_abs_a += np.where(active, np.abs(clipped), 0.0)
        ended = np.flatnonzero(active & (term | trunc))
        for i in ended:
            c = curves[i]
            length = int(cars.elapsed[i])
            c["env_return"].append(ep_ret[i])
            c["shaped_return"].append(ep_shaped[i])
            c["length"].append(length)
            c["reached_goal"].append(bool(term[i]))
            c["max_position"].append(float(ep_max_pos[i]))
            c["mean_abs_action"].append(ep_abs_a[i] / length)
            ep_ret[i] = ep_shaped[i] = ep_abs_a[i] = 0.0
            ep_max_pos[i] = -np.inf
            done_episodes[i] += 1
            if done_episodes[i] >= episodes:
                active[i] = False
            else:
                cars.reset([i])
        restarted = np.zeros(n, dtype=bool)
        restarted[ended] = active[ended]
        obs = cars.observe()
        x = scale_observation(obs)
        post = active & (~ahead | restarted)
        mean, std = _policy_head(params, x, dtype)  # after the update: a_{t+1} and its log-prob
        fresh_action = _sample(mean, std, noise, np.flatnonzero(post))
        action = torch.where(torch.from_numpy(post), fresh_action, next_action)
        phi_prev = t(np.where(restarted, 0.0, phi_sa))
        if on_progress is not None and int(done_episodes.min()) > reported:
            reported = int(done_episodes.min())
            on_progress(reported)

    results = []
    for i, c in enumerate(curves):
        curve = curve_arrays(c)
        results.append(RunResult(curve=curve, env_steps=int(curve["length"].sum()), status=status[i],
                                 params={"flat": params.flat[params.agent_of == i].clone()}))
    return results


def train(env: MountainCarConfig, scheme: potentials.Scheme | str, algo: AcNNConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None) -> RunResult:
    """One run: the batched trainer with a batch of one."""
    return train_batch(env, [Member(scheme, algo, seed)], episodes, on_progress)[0]


def train_reference(env: MountainCarConfig, scheme: potentials.Scheme | str, algo: AcNNConfig, seed: int,
                    episodes: int, on_step: Callable[[dict], None] | None = None) -> RunResult:
    """The plain single-agent loop: gymnasium's env, ``nn.Module``s, ``torch.optim.Adam``. The oracle.

    Potentials are called one state at a time (never the vectorized path). ``on_step(step)`` gets
    a dict per step: obs, info, action (the clipped one the env ran), reward, next_obs, next_info,
    terminated, truncated, shaped_reward (r + F).
    """
    scheme = potentials.as_scheme(scheme, env.name)
    pot = scheme.potential
    dtype = DTYPES[algo.dtype]
    policy, value = init_networks(seed, list(algo.hidden), algo.dtype)
    opt_pi = torch.optim.Adam(policy.parameters(), lr=algo.lr_actor)
    opt_v = torch.optim.Adam(value.parameters(), lr=algo.lr_critic)
    gym_env = gym.make(mc.GYM_ID, max_episode_steps=env.max_episode_steps)
    noise = np.random.default_rng([seed, 1])
    code = shaping.scheme_id(scheme.name)

    def phi(kind, o, a, info):  # this scheme's potential of one state (0 if it uses the other kind)
        if pot is None or pot.kind != kind:
            return 0.0
        if kind == "state":
            return pot(o, info)
        return pot(o, info, np.array([min(max(a, -1.0), 1.0)], dtype=np.float32))  # the action the env runs

    def sample(obs):
        with torch.no_grad():
            head = policy(torch.tensor(scale_observation(obs), dtype=dtype))
            std = nn.functional.softplus(head[1]) + SIGMA_FLOOR
            return float(head[0] + std * float(noise.standard_normal()))

    curve = empty_curve(MOUNTAIN_CAR_COLUMNS)
    obs, info = gym_env.reset(seed=seed)
    for _ in range(episodes):
        a = sample(obs)
        phi_prev, ret, shaped_ret, max_pos, abs_a, t = 0.0, 0.0, 0.0, -np.inf, 0.0, 0
        while True:
            clipped = np.float32(min(max(a, -1.0), 1.0))
            obs2, r, term, trunc, info2 = gym_env.step(np.array([clipped], dtype=np.float32))
            if env.action_cost != mc.GYM_ACTION_COST:
                r = (100.0 if term else 0.0) - float(clipped) ** 2 * env.action_cost
            t += 1
            a2 = sample(obs2) if code == shaping.AHEAD and not term else 0.0
            phi_s, phi_sa = phi("state", obs, None, info), phi("action", obs, a, info)
            phi_next = 0.0 if term else phi("state", obs2, None, info2)
            phi_next_sa = 0.0 if term or code != shaping.AHEAD else phi("action", obs2, a2, info2)
            x = torch.tensor(np.stack([scale_observation(obs), scale_observation(obs2)]), dtype=dtype)
            v = value(x)[:, 0]
            head = policy(x[0])
            std = nn.functional.softplus(head[1]) + SIGMA_FLOOR
            log_prob = _log_prob(head[0], std, torch.tensor(a, dtype=dtype))
            shaped, delta, target = shaping.shaped_td.py_func(
                code, r, algo.gamma, float(term), phi_s, phi_next, phi_sa, phi_next_sa, phi_prev,
                v[0].detach(), v[1].detach())
            opt_pi.zero_grad()
            opt_v.zero_grad()
            (-(delta * v[0]) - target * log_prob).backward()
            opt_pi.step()
            opt_v.step()
            if on_step is not None:
                on_step(dict(obs=obs, info=info, action=np.array([clipped], dtype=np.float32), reward=r,
                             next_obs=obs2, next_info=info2, terminated=term, truncated=trunc,
                             shaped_reward=float(shaped)))
            ret += r
            shaped_ret += float(shaped)
            max_pos = max(max_pos, float(obs2[0]))
            abs_a += abs(float(clipped))
            if term or trunc:
                break
            a = a2 if code == shaping.AHEAD else sample(obs2)
            phi_prev = phi_sa
            obs, info = obs2, info2
        for k, val in zip(curve, (ret, shaped_ret, t, bool(term), max_pos, abs_a / t)):
            curve[k].append(val)
        obs, info = gym_env.reset()
    out = curve_arrays(curve)
    return RunResult(curve=out, env_steps=int(out["length"].sum()))
