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

Each way the authors' mountain-car notebook differs is an option (``AcNNConfig``; the defaults are
the behaviour above): the actor's and the critic's own layer sizes, ELU or ReLU, Glorot-uniform
init with zero biases, inputs standardised by uniform draws of the observation box, a time limit
that ends the TD target, the log of the clipped action's density + 1e-5, look-back's add-back, TF1's
Adam and the squared-error critic loss. All of them run in the fused kernel and the plain loop.

Batching: every agent's parameters (policy, then value) are one row of a (N, P) array, and per
lockstep two compiled calls do the learning for all active agents (``fused``): the forward passes,
AC-PBA's gradients and Adam with per-agent learning rates and step counts, and the policy's
samples. Agents stay exactly independent (a run's bytes do not depend on its batch) and a
finished or diverged agent is simply masked out. Every sum runs in a fixed order with this
package's own transcendentals, so the bytes do not depend on the CPU numba compiles for. The
agents step their env's compiled twin if its spec has one (mountain car), else one gymnasium env
each (``pba_bench.envs.vector``), and each agent's potentials get its own info dict. The seed fixes
the initial networks (``torch.manual_seed``: PyTorch's default init), the env (``reset(seed=seed)``,
then ``reset()``) and the action noise (``default_rng([seed, 1])``: standard normals, or one
uniform per categorical draw), identically for every scheme. ``scripts/ac_nn_torch.py`` keeps the
torch batched trainer this replaced, as the benchmark's baseline.

``train_reference`` is the plain single-agent loop over ``gymnasium.make`` with ``nn.Module``s and
``torch.optim.Adam``: the oracle the batched trainer is tested against.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch
from gymnasium import spaces as gym_spaces
from torch import nn

from pba_bench import potentials, shaping
from pba_bench.config import AcNNConfig, Plain
from pba_bench.envs import registry
from pba_bench.envs.vector import GymBatch
from pba_bench.config import require
from pba_bench.errors import BatchMismatchError
from pba_bench.trainers import diagnostics as diagnostics_, episodes as episodes_, evaluation as evaluation_, fused
from pba_bench.trainers import run as run_
from pba_bench.trainers.result import CURVE_COLUMNS, RunResult, curve_arrays, empty_curve
from pba_bench.trainers.spaces import ActionHead, action_head, observation_encoder

NOISE_BLOCK = 1024
SIGMA_FLOOR = 1e-5
DENSITY_FLOOR = fused.DENSITY_FLOOR
DTYPES = {"float32": torch.float32, "float64": torch.float64}
# One stacked network layout and precision per batch: (the key a mismatch names, what it reads)
SHARED_NETWORKS = (("actor_hidden", lambda a: a.actor_sizes), ("critic_hidden", lambda a: a.critic_sizes),
                   ("activation", lambda a: a.activation), ("dtype", lambda a: a.dtype))
ACTIVATIONS = {"tanh": (nn.Tanh, np.tanh, fused.TANH), "relu": (nn.ReLU, lambda h: np.maximum(h, 0), fused.RELU),
               "elu": (nn.ELU, lambda h: np.where(h > 0, h, np.expm1(np.minimum(h, 0))), fused.ELU)}
CRITIC_SCALES = {"half_squared": 1.0, "squared": 2.0}  # algo.critic_loss: the factor of -delta grad V
STANDARDIZE_DRAWS = 10_000  # input_scaling=standardize: uniform draws of the observation box (the notebook's)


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


def _mlp(sizes: list[int], activation: str, init: str) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        linear = nn.Linear(a, b)
        if init == "glorot_zero_bias":  # TF1's dense-layer default: Glorot-uniform weights, zero biases
            nn.init.xavier_uniform_(linear.weight)
            nn.init.zeros_(linear.bias)
        layers.append(linear)
        if i < len(sizes) - 2:
            layers.append(ACTIVATIONS[activation][0]())
    return nn.Sequential(*layers)


def init_networks(seed: int, hidden: list[int], dtype: str, obs_width: int = 2, head_width: int = 2, *,
                  critic_hidden: list[int] | None = None, activation: str = "tanh",
                  init: str = "torch_default") -> tuple[nn.Sequential, nn.Sequential]:
    """(policy, value) MLPs under ``torch.manual_seed(seed)``, the policy's layers drawn first: the
    policy maps ``obs_width`` inputs through ``hidden`` to ``head_width`` outputs, the value through
    ``critic_hidden`` (None: ``hidden``) to one (defaults: mountain car); ``activation`` between
    layers; ``init`` PyTorch's default or Glorot-uniform weights with zero biases."""
    with torch.random.fork_rng():
        torch.manual_seed(seed)
        policy = _mlp([obs_width, *hidden, head_width], activation, init)
        value = _mlp([obs_width, *(hidden if critic_hidden is None else critic_hidden), 1], activation, init)
    return policy.to(DTYPES[dtype]), value.to(DTYPES[dtype])


def networks(seed: int, algo: AcNNConfig, obs_width: int, head_width: int) -> tuple[nn.Sequential, nn.Sequential]:
    """``init_networks`` with an algo config's sizes, activation, init and dtype."""
    return init_networks(seed, list(algo.actor_sizes), algo.dtype, obs_width, head_width,
                         critic_hidden=list(algo.critic_sizes), activation=algo.activation, init=algo.init)


def standardizer(obs_space, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(mean, std) of ``STANDARDIZE_DRAWS`` uniform draws of a bounded Box (flattened), from
    ``default_rng([seed, 2])``: what the authors' ``StandardScaler`` fits on
    ``observation_space.sample()`` draws (population std; a zero std counts as 1, as sklearn's)."""
    low, high = (np.asarray(b, np.float64).reshape(-1) for b in (obs_space.low, obs_space.high))
    draws = np.random.default_rng([int(seed), 2]).uniform(low, high, (STANDARDIZE_DRAWS, low.size))
    std = draws.std(axis=0)
    return draws.mean(axis=0), np.where(std > 0, std, 1.0)


def check_spaces_for_options(cfg: Plain) -> None:
    """``ConfigError`` in one line if ``algo.input_scaling=standardize`` meets an observation space that
    is not a Box with finite bounds, or ``algo.log_prob=clipped_density`` Discrete actions; part of validation."""
    env = registry.spec(cfg.env.name).schema(**cfg.env)
    obs_space, act_space = registry.spaces(env)
    require(cfg.algo.input_scaling != "standardize" or (
        isinstance(obs_space, gym_spaces.Box) and np.isfinite(obs_space.low).all() and np.isfinite(obs_space.high).all()),
        "algo.input_scaling", cfg.algo.input_scaling,
        f"env here: standardize draws uniformly from a Box with finite bounds, and {registry.describe(env)} observes {obs_space}")
    require(cfg.algo.log_prob != "clipped_density" or isinstance(act_space, gym_spaces.Box), "algo.log_prob",
            cfg.algo.log_prob, f"unclipped here: {registry.describe(env)} has {act_space} actions, no density to clip")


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


def step_diagnostics(head: ActionHead, out: torch.Tensor, delta, value_s, shaping, policy: nn.Module,
                     value: nn.Module) -> list[float]:
    """One update's diagnostics as torch computes them, after ``backward`` (``fused.DIAGNOSTICS``
    order): |delta|, V(s), the entropy of the policy at s (outputs ``out``), |F|, and the L2 norms
    of the policy's and the value's gradients."""
    out, value_s = out.detach(), torch.as_tensor(value_s).detach()
    if head.kind == "categorical":
        entropy = torch.distributions.Categorical(logits=out).entropy()
    else:
        std = nn.functional.softplus(out[..., head.n:]) + SIGMA_FLOOR
        entropy = torch.distributions.Normal(out[..., :head.n], std, validate_args=False).entropy().sum(-1)

    def norm(net):
        return math.sqrt(sum(float((p.grad.double() ** 2).sum()) for p in net.parameters()))

    return [abs(float(delta)), float(value_s), float(entropy), abs(float(shaping)), norm(policy), norm(value)]


def _env_batch(env, env_spec, seeds: list[int], head: ActionHead):
    """The N agents' envs: the spec's compiled twin where it has one, else one gymnasium env each."""
    if env_spec.batched_twin is not None:
        return env_spec.batched_twin(env, seeds)
    return GymBatch(lambda: env_spec.make(env), seeds, head.for_env)


def _layout(env, env_spec=None):
    """(encode, obs width, action head) of an env config's spaces."""
    obs_space, act_space = registry.spaces(env)
    encode, width = observation_encoder(obs_space, (env_spec or registry.spec(env.name)).scale_observation)
    return encode, width, action_head(act_space)


def standardizer_of(env, algo: AcNNConfig, seed: int) -> tuple[np.ndarray, np.ndarray] | None:
    """A run's ``standardizer`` with ``algo.input_scaling=standardize``; None with ``env``."""
    return standardizer(registry.spaces(env)[0], seed) if algo.input_scaling == "standardize" else None


def run_encoder(base: Callable, fit: tuple[np.ndarray, np.ndarray] | None) -> Callable:
    """What one run's networks see of a batch of raw observations: ``base`` (the env's map,
    ``input_scaling=env``: ``fit`` None) or (obs - mean) / std of its ``standardizer_of``. Only the
    networks' inputs: potentials, curves and evaluation keep the raw observations."""
    if fit is None:
        return base
    mean, std = fit
    return lambda obs: (np.asarray(obs, np.float64).reshape(len(obs), mean.size) - mean) / std


def batch_encoder(base: Callable, fits: list) -> Callable:
    """``run_encoder`` of every run at once (``fits``: each run's ``standardizer_of``): row i of a
    batch of observations is run i's."""
    standardized = np.array([f is not None for f in fits])
    if not standardized.any():
        return base
    width = next(f[0].size for f in fits if f is not None)
    mean = np.stack([np.zeros(width) if f is None else f[0] for f in fits])  # unused rows: base(obs) there
    std = np.stack([np.ones(width) if f is None else f[1] for f in fits])

    def encode(obs: np.ndarray) -> np.ndarray:
        raw = np.asarray(obs, np.float64).reshape(len(obs), mean.shape[1])
        return np.where(standardized[:, None], (raw - mean) / std, base(obs))
    return encode


class FusedNets:
    """Every agent's (policy, value) parameters as row i of one (N, P) array, in ``fused``'s layout:
    the policy's layers, then the value's, each a weight (in, out) row-major then a bias."""

    def __init__(self, pairs: list[tuple[nn.Sequential, nn.Sequential]], dtype: str, activation: str = "tanh"):
        self.activation = activation
        rows = []
        for policy, value in pairs:
            parts = []
            for net in (policy, value):
                for lin in (m for m in net if isinstance(m, nn.Linear)):
                    parts += [lin.weight.detach().T.reshape(-1), lin.bias.detach()]
            rows.append(torch.cat(parts).to(DTYPES[dtype]).numpy())
        self.p = np.ascontiguousarray(np.stack(rows))
        policy, value = pairs[0]
        self.policy_sizes = self._sizes(policy)
        self.value_sizes = self._sizes(value)
        self.pi_w, self.pi_b, self.n_policy = self._offsets(self.policy_sizes, 0)
        self.v_w, self.v_b, end = self._offsets(self.value_sizes, self.n_policy)
        assert end == self.p.shape[1]
        self.width = int(max(self.policy_sizes.max(), self.value_sizes.max()))
        self.layers = max(len(self.policy_sizes), len(self.value_sizes))

    def layout(self, head: ActionHead) -> fused.Layout:
        """The kernels' view of these networks and of the action head (its bounds: float64, empty
        for a categorical)."""
        kind = fused.GAUSSIAN if head.kind == "gaussian" else fused.CATEGORICAL
        code = ACTIVATIONS[self.activation][2]
        low, high = ((np.asarray(head.low, np.float64), np.asarray(head.high, np.float64)) if head.kind == "gaussian"
                     else (np.zeros(0), np.zeros(0)))
        return fused.Layout(self.n_policy, self.pi_w, self.pi_b, self.policy_sizes, code, self.v_w, self.v_b,
                            self.value_sizes, code, kind, head.n, low, high)

    @staticmethod
    def _sizes(net: nn.Sequential) -> np.ndarray:
        linears = [m for m in net if isinstance(m, nn.Linear)]
        return np.array([linears[0].in_features, *(lin.out_features for lin in linears)], dtype=np.int64)

    @staticmethod
    def _offsets(sizes: np.ndarray, start: int) -> tuple[np.ndarray, np.ndarray, int]:
        w_off, b_off, at = [], [], start
        for fin, fout in zip(sizes[:-1], sizes[1:]):
            w_off.append(at)
            b_off.append(at + fin * fout)
            at += fin * fout + fout
        return np.array(w_off, np.int64), np.array(b_off, np.int64), at

    def flat(self, i: int) -> np.ndarray:
        """Agent i's parameters, in the layout above."""
        return self.p[i].copy()

    def actor_critic(self, i: int) -> dict[str, np.ndarray]:
        """Agent i's parameters as a run's ``params``: ``actor`` (the policy's layers) and ``critic``
        (the value's), each in the layout above (copies)."""
        return {"actor": self.p[i, :self.n_policy].copy(), "critic": self.p[i, self.n_policy:].copy()}

    def policy_outputs(self, i: int, x: np.ndarray) -> np.ndarray:
        """Agent i's policy outputs (logits, or means then pre-softplus scales) for encoded
        observations ``x`` (k, width): plain numpy (evaluation only; training uses ``fused``)."""
        row = self.p[i]
        h = np.asarray(x, row.dtype)
        last = len(self.policy_sizes) - 2
        for layer, (fin, fout) in enumerate(zip(self.policy_sizes[:-1], self.policy_sizes[1:])):
            w = row[self.pi_w[layer]:self.pi_w[layer] + fin * fout].reshape(fin, fout)
            h = h @ w + row[self.pi_b[layer]:self.pi_b[layer] + fout]
            if layer < last:  # the activation between layers, none after the output layer
                h = ACTIVATIONS[self.activation][1](h)
        return h


def deterministic_policy(nets: FusedNets, i: int, encode: Callable, head: ActionHead) -> Callable:
    """Agent i's evaluation policy, obs batch -> env actions: the argmax logit (Discrete) or the
    Gaussian's mean clipped to the bounds (Box)."""
    def act(obs: np.ndarray) -> np.ndarray:
        out = nets.policy_outputs(i, encode(obs))
        return head.env_actions(np.argmax(out, axis=1) if head.kind == "categorical" else out[:, :head.n])
    return act


def check_shared_networks(algos: list[AcNNConfig]) -> None:
    """``BatchMismatchError`` naming the key unless every member has the same layer sizes (``hidden``,
    or ``actor_hidden`` / ``critic_hidden``), ``activation`` and ``dtype`` (one stacked network layout
    and precision per batch)."""
    for key, read in SHARED_NETWORKS:
        values = [read(a) for a in algos]
        if key.endswith("_hidden") and all(getattr(a, key) is None for a in algos):
            key = "hidden"  # the sizes came from algo.hidden alone
        if any(v != values[0] for v in values):
            raise BatchMismatchError(f"algo.{key}: members of one batch share the networks' shape and dtype, "
                                     f"but they have {sorted(set(map(str, values)))}")


def train_batch(env, members: list[Member], episodes: int, on_progress: Callable[[int], None] | None = None,
                evaluation: evaluation_.Plan | None = None) -> list[RunResult]:
    """``train_batch_runs`` of ``Run``s made from these objects (one per member)."""
    runs = [run_.of(env, m.scheme, m.algo, m.seed, episodes, evaluation) for m in members]
    return train_batch_runs(runs, on_progress)


def train_batch_runs(runs: list, on_progress: Callable[[int], None] | None = None,
                     on_done: Callable[[int, RunResult], None] | None = None) -> list[RunResult]:
    """Train every ``Run`` for its episodes in lockstep; one ``RunResult`` per run; ``on_done(i,
    result)`` once per run, as soon as run i ends its last episode (its parameters no longer
    change), or at the end for a run that stopped otherwise (diverged).

    The runs share their env, episode budget, ``hidden`` and ``dtype`` (``BatchMismatchError``
    naming the key otherwise); each has its own seed, scheme, learning rates and gamma. Per
    lockstep the learning happens in two compiled calls (``fused.update`` for every active agent,
    ``fused.sample`` for the actions); Python steps the env and evaluates potentials. A member whose
    loss term turns non-finite stops with status ``diverged``; its parameters keep their last
    finite values. Each run's evaluation plan runs its episodes after its due training episodes.
    """
    n = len(runs)
    env, env_spec, episodes = runs[0].env, runs[0].env_spec, runs[0].episodes
    algo0 = runs[0].algo
    check_shared_networks([r.algo for r in runs])
    base_encode, obs_width, head = _layout(env, env_spec)
    fits = [standardizer_of(r.env, r.algo, r.seed) for r in runs]  # fitted once per run, for training and evaluation
    encode = batch_encoder(base_encode, fits)
    nets = FusedNets([networks(r.seed, r.algo, obs_width, head.width) for r in runs], algo0.dtype, algo0.activation)
    p = nets.p
    params = fused.Params(p, np.zeros_like(p), np.zeros_like(p))
    layout = nets.layout(head)
    dt = p.dtype.type  # Adam's arithmetic runs in the parameters' dtype
    schemes = [r.scheme for r in runs]
    codes = np.array([shaping.scheme_id(sc.name) for sc in schemes], dtype=np.int64)
    state_groups, action_groups = _potential_groups(schemes, "state"), _potential_groups(schemes, "action")
    ahead = codes == shaping.AHEAD
    envs = _env_batch(env, env_spec, [r.seed for r in runs], head)
    recording = any(r.evaluation.diagnostics for r in runs)  # one kernel call serves the batch
    book = episodes_.Lockstep(n, episodes, env_spec.episode_stats(n), envs.reset,
                              [evaluation_.Recorder(r) for r in runs], diagnostics_.NEURAL if recording else ())
    agents = fused.Agents(codes, np.array([r.algo.gamma for r in runs], dtype=np.float64),
                          np.array([r.algo.lr_actor for r in runs], dtype=p.dtype),
                          np.array([r.algo.lr_critic for r in runs], dtype=p.dtype), book.active,
                          np.array([r.algo.lookback_addback for r in runs], dtype=np.bool_),
                          np.array([r.algo.log_prob == "clipped_density" for r in runs], dtype=np.bool_),
                          np.array([r.algo.adam == "tf" for r in runs], dtype=np.bool_),
                          np.array([CRITIC_SCALES[r.algo.critic_loss] for r in runs]))
    # truncation=terminal: a time-limit end is terminal for the TD target (and for phi(s'), a')
    truncation_ends = np.array([r.algo.truncation == "terminal" for r in runs])
    encoders = [run_encoder(base_encode, fit) for fit in fits]
    noise = Noise([r.seed for r in runs], head)
    cols = head.n if head.kind == "gaussian" else 1
    acts, acts2 = np.zeros((n, nets.layers, nets.width), p.dtype), np.zeros((n, nets.layers, nets.width), p.dtype)
    policy_acts = np.zeros_like(acts)  # the policy's activations where each agent's action was drawn
    g, spare, grad = np.zeros((n, nets.width), p.dtype), np.zeros((n, 2, nets.width), p.dtype), np.zeros_like(p)
    shaped, diverged = np.zeros(n), np.zeros(n, dtype=np.bool_)
    diag = np.zeros((n, fused.DIAGNOSTICS if recording else 0))
    everyone = np.arange(n)

    def draw(x: np.ndarray, agents_: np.ndarray, into: np.ndarray) -> np.ndarray:
        out = np.zeros((n, cols))
        if agents_.size:
            eps = noise.draw(agents_).reshape(agents_.size, cols)
            fused.sample(p, layout, x, agents_, eps, into, out)
        return out

    def env_actions(sampled: np.ndarray) -> np.ndarray:
        return head.env_actions(sampled if head.kind == "gaussian" else sampled[:, 0])

    def current_infos() -> list[dict] | None:  # each agent's last info, as the potentials read them
        return None if envs.infos is None else list(envs.infos)

    def final(result: RunResult, run: run_.Run) -> RunResult:
        if not run.evaluation.diagnostics:
            result.diagnostics = None
        return result

    delivered: set[int] = set()

    def deliver(i: int) -> None:  # a finished member is written at once: an interruption keeps it
        delivered.add(i)
        on_done(i, final(book.result(i, nets.actor_critic(i)), runs[i]))

    if on_done is not None:
        book.on_retired = deliver

    def evaluate(i: int) -> tuple:  # agent i's evaluation policy, with the parameters after this step's update
        return deterministic_policy(nets, i, encoders[i], head), head.for_env, lambda: nets.actor_critic(i)

    active = book.active
    envs.reset(everyone)
    obs = envs.observe()
    x = encode(obs)
    action = draw(x, everyone, policy_acts)
    cached = np.ones(n, dtype=bool)  # policy_acts[i] is the policy at agent i's s, with today's parameters
    phi_prev = np.zeros(n)
    infos = current_infos()
    phi_s = _evaluate(state_groups, active, obs, None, infos)
    steps = 0
    b1, b2, eps_adam = 0.9, 0.999, 1e-8
    adam_constants = dt(1 - b1), dt(b2), dt(1 - b2), dt(eps_adam)

    while active.any():
        env_action = env_actions(action)
        obs2, reward, term, trunc = envs.step(env_action, active)
        infos2 = current_infos()
        x2 = encode(obs2)
        ends = term | (trunc & truncation_ends)  # where the TD target stops
        # Look-ahead: draw a' ~ pi(.|s') before the update; never where the target stops.
        next_action = draw(x2, np.flatnonzero(active & ahead & ~ends), acts)

        alive = active & ~ends
        seen_action = head.for_potentials(env_action)
        seen_next = head.for_potentials(env_actions(next_action))
        phi_next = _evaluate(state_groups, alive, obs2, None, infos2)
        phi_sa = _evaluate(action_groups, active, obs, seen_action, infos)
        phi_next_sa = _evaluate(action_groups, alive & ahead, obs2, seen_next, infos2)
        steps += 1  # Adam's step count: every active agent has taken the same number
        diverged[:] = False
        fused.update(params, layout,
                     fused.Transition(x, x2, action, reward, ends, phi_s, phi_next, phi_sa, phi_next_sa, phi_prev),
                     agents, fused.AdamStep(*adam_constants, dt(1 / (1 - b1 ** steps)), dt(math.sqrt(1 - b2 ** steps))),
                     fused.Scratch(acts, acts2, policy_acts, cached, g, spare, grad), shaped, diverged, diag)
        if diverged.any():
            book.diverge(diverged, envs.elapsed)

        book.accumulate(reward, shaped, obs2, env_action, diag if recording else None)
        restarted = book.end_episodes(term, trunc, envs.elapsed, evaluate)
        obs = envs.observe()
        infos = current_infos()
        x = encode(obs)
        # phi(s) of the next step: phi(s') where the episode goes on; an agent whose env was reset
        # has a new s (its s' was terminal, or the last state before a time limit)
        phi_s = phi_next
        if state_groups and restarted.any():
            phi_s = np.where(restarted, _evaluate(state_groups, restarted, obs, None, infos), phi_next)
        post = active & (~ahead | restarted)
        action = np.where(post[:, None], draw(x, np.flatnonzero(post), policy_acts), next_action)  # after the update
        cached = post  # look-ahead's a' was drawn before the update: its activations are stale
        phi_prev = np.where(restarted, 0.0, phi_sa)
        done = book.slowest_done()
        if on_progress is not None and done is not None:
            on_progress(done)

    if hasattr(envs, "close"):
        envs.close()
    results = [final(result, run) for run, result in zip(runs, book.results(nets.actor_critic))]
    for i in sorted(set(range(n)) - delivered) if on_done is not None else ():
        on_done(i, results[i])
    return results


def train(env, scheme: potentials.Scheme | str, algo: AcNNConfig, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, evaluation: evaluation_.Plan | None = None) -> RunResult:
    """One run: the batched trainer with a batch of one."""
    return train_batch(env, [Member(scheme, algo, seed)], episodes, on_progress, evaluation)[0]


def train_run(run: run_.Run, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """One ``Run``: the batched trainer with a batch of one."""
    return train_batch_runs([run], on_progress)[0]


def greedy(run: run_.Run, result: RunResult) -> tuple[Callable, Callable]:
    """The deterministic policy of a finished run's parameters (``params["actor"]``, ``["critic"]``): the argmax logit
    (Discrete) or the Gaussian's mean clipped to the bounds (Box), on raw observations; and the
    action head's map to what ``env.step`` takes."""
    nets, encode, head = _saved_networks(run, result)
    return deterministic_policy(nets, 0, encode, head), head.for_env


def _saved_networks(run: run_.Run, result: RunResult) -> tuple[FusedNets, Callable, ActionHead]:
    """(networks of one agent holding ``result.params``' actor and critic, the observation encoder,
    the action head) of a finished run."""
    base_encode, obs_width, head = _layout(run.env, run.env_spec)
    nets = FusedNets([networks(run.seed, run.algo, obs_width, head.width)], run.algo.dtype, run.algo.activation)
    nets.p[0] = np.concatenate([result.params["actor"], result.params["critic"]])
    return nets, run_encoder(base_encode, standardizer_of(run.env, run.algo, run.seed)), head


def sampler(run: run_.Run, result: RunResult, rng: np.random.Generator) -> tuple[Callable, Callable]:
    """The stochastic policy of a finished run's parameters, sampled with ``rng``: mean + std * a
    standard normal, clipped to the bounds (Box), or the categorical (Discrete)."""
    nets, encode, head = _saved_networks(run, result)

    def act(obs: np.ndarray) -> np.ndarray:
        out = nets.policy_outputs(0, encode(obs))
        if head.kind == "categorical":
            probs = evaluation_.softmax_rows(out)
            return head.env_actions(evaluation_.sampled_table_policy(probs, rng)(np.arange(len(out))))
        std = np.logaddexp(0.0, out[:, head.n:]) + SIGMA_FLOOR  # softplus
        return head.env_actions(out[:, :head.n] + std * rng.standard_normal(std.shape))
    return act, head.for_env


class TfAdam(torch.optim.Optimizer):
    """TF1's ``AdamOptimizer`` (its ApplyAdam kernel), for the plain loop's ``algo.adam=tf``:
    alpha_t = lr sqrt(1 - b2**t) / (1 - b1**t); m += (g - m)(1 - b1); v += (g**2 - v)(1 - b2);
    w -= m alpha_t / (sqrt(v) + eps), i.e. eps added to the uncorrected sqrt(v) (TF's epsilon-hat)."""

    def __init__(self, params, lr: float, betas: tuple[float, float] = (0.9, 0.999), eps: float = 1e-8):
        super().__init__(params, dict(lr=lr, betas=betas, eps=eps))

    @torch.no_grad()
    def step(self, closure=None):
        for group in self.param_groups:
            b1, b2 = group["betas"]
            for w in group["params"]:
                state = self.state[w]
                if not state:
                    state.update(t=0, m=torch.zeros_like(w), v=torch.zeros_like(w))
                state["t"] += 1
                t = state["t"]
                alpha = group["lr"] * (math.sqrt(1 - b2 ** t) * (1 / (1 - b1 ** t)))
                m, v, g = state["m"], state["v"], w.grad
                m += (g - m) * (1 - b1)
                v += (g * g - v) * (1 - b2)
                w -= m * alpha / (v.sqrt() + group["eps"])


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
    base_encode, obs_width, head = _layout(env)
    encode = run_encoder(base_encode, standardizer_of(env, algo, seed))
    policy, value = networks(seed, algo, obs_width, head.width)
    optimizer = TfAdam if algo.adam == "tf" else torch.optim.Adam
    opt_pi = optimizer(policy.parameters(), lr=algo.lr_actor)
    opt_v = optimizer(value.parameters(), lr=algo.lr_critic)
    critic_scale = CRITIC_SCALES[algo.critic_loss]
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
    diag_rows = []
    obs, info = gym_env.reset(seed=seed)
    for _ in range(episodes):
        a = draw(obs)
        phi_prev, ret, shaped_ret, t = 0.0, 0.0, 0.0, 0
        diag_sum = np.zeros(len(diagnostics_.NEURAL))
        while True:
            ran = head.env_actions(a.numpy()[None])[0]
            obs2, r, term, trunc, info2 = gym_env.step(head.for_env(ran))
            t += 1
            end = term or (trunc and algo.truncation == "terminal")  # where the TD target stops
            a2 = draw(obs2) if code == shaping.AHEAD and not end else torch.zeros_like(a)
            phi_s, phi_sa = phi("state", obs, None, info), phi("action", obs, a, info)
            phi_next = 0.0 if end else phi("state", obs2, None, info2)
            phi_next_sa = 0.0 if end or code != shaping.AHEAD else phi("action", obs2, a2, info2)
            x = torch.stack([x_of(obs), x_of(obs2)])
            v = value(x)[:, 0]
            out = policy(x[0])
            if algo.log_prob == "clipped_density":
                clipped = torch.clamp(a, torch.as_tensor(head.low, dtype=dtype), torch.as_tensor(head.high, dtype=dtype))
                logp = torch.log(torch.exp(log_prob(head, out, clipped)) + DENSITY_FLOOR)
            else:
                logp = log_prob(head, out, a)
            shaped, delta, target = shaping.shaped_td.py_func(
                code, float(r), algo.gamma, float(end), phi_s, phi_next, phi_sa, phi_next_sa, phi_prev,
                v[0].detach(), v[1].detach(), 0.0, algo.lookback_addback)
            opt_pi.zero_grad()
            opt_v.zero_grad()
            (-(delta * v[0]) * critic_scale - target * logp).backward()
            diag_sum += step_diagnostics(head, out, delta, v[0], float(shaped) - float(r), policy, value)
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
        diag_rows.append(diag_sum / t)
        obs, info = gym_env.reset()
    gym_env.close()
    out = curve_arrays(curve)
    rows = np.array(diag_rows).reshape(-1, len(diagnostics_.NEURAL))
    return RunResult(curve=out, env_steps=int(out["length"].sum()),
                     diagnostics={k: rows[:, j] for j, k in enumerate(diagnostics_.NEURAL)})
