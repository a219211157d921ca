"""The algorithm registry: every ``algo=<name>`` choice and its ``AlgoSpec``, the twin of ``EnvSpec``.

A new learner is one module (its ``train_run``, and ``train_batch_runs`` where it trains many runs in
lockstep), one ``AlgoSpec`` in ``ALGOS`` and one ``conf/algo/<name>.yaml`` naming its schema; the
tests parametrised over ``ALGOS`` (bad values, determinism, batch = alone, resume, the docs'
key tables) pick it up. Every table that once repeated an algo's name derives from its entry:
schemas, spaces, schemes, numerics versions, validation, dispatch, lockstep batching, batchable
and tunable keys, what a rerun promises. Trainers are named by import path and loaded on first
use, so that the registry imports neither torch nor Stable-Baselines3.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pba_bench import config, zoo
from pba_bench.config import finite, require
from pba_bench.errors import ConfigError

# What a rerun of a training run promises (docs/reproducing.md#what-a-rerun-promises).
EVERY_CPU = "every x86-64 CPU with AVX2 and FMA"  # compiled/fused code in a fixed order, no BLAS, no fastmath
ITS_CPU = "the CPU that made it"  # torch float32 (SB3): kernels chosen per CPU
ALL_SCHEMES = ("none", "pbrs", "ahead", "back")
ADVICE_SCHEMES = ("dpba", "pies")  # a potential learned from an advice reward (trainers/td_control.py)
LEARNING_RATES = ("lr_actor", "lr_critic", "lr")


def no_checks(cfg) -> None:
    """A learner without rules of its own beyond its schema's types."""


@dataclass(frozen=True)
class AlgoSpec:
    """A learner's contract. Required: ``name``, ``schema``, ``trainer``, its spaces and schemes.

    - ``schema``: the dataclass of its ``algo`` keys (defaults = the YAML's); ``schema_name`` its
      ConfigStore entry under ``algo/`` (learners of one family may share one);
    - ``trainer``: ``"module:function"``, ``function(run, on_progress) -> RunResult`` (a
      ``pba_bench.trainers.run.Run``); ``batch_trainer``: ``function(runs, on_progress) -> [RunResult]``
      for learners that train packed runs in lockstep (None: one after another);
    - ``observations`` / ``actions``: the gymnasium space kinds it trains on;
    - ``schemes``: the shaping schemes it implements (any other is one line before any work);
    - ``numerics_version``: bumped when the same config and seed would give other numbers;
    - ``reproducible_on``: ``EVERY_CPU`` or ``ITS_CPU``, what ``pba-bench-rerun`` promises;
    - ``validate(cfg)``: ``ConfigError`` for its own keys and combinations (after the schema, the
      env and the spaces are checked);
    - ``batchable_keys``: result keys (dotted) in which members of one lockstep batch may differ;
    - ``tunable_keys``: the keys the suite's tuning may vary (``pba_bench.report.suite``);
    - ``tasks``: the tasks it serves besides ``exact`` (an env analysis that trains nothing);
    - ``lookback_starts``: the ``scheme.lookback_start`` values it implements;
    - ``terminal_potential_tasks``: the tasks in which ``scheme.terminal_potential`` may be non-zero;
    - ``greedy``: ``"module:function"``, ``function(run, result) -> (act, for_env)``: the
      deterministic policy of a run's final parameters (``act``: obs batch -> actions; ``for_env``:
      one action -> what ``env.step`` takes), as its evaluation episodes play it, from a result
      whose ``params`` (or ``saved`` files) are the run's saved policy (``trainers.saved``); None
      where a learner saves none (a user's learner);
    - ``sampler``: ``"module:function"``, ``function(run, result, rng) -> (act, for_env)``: the
      stochastic policy the learner trained with, drawing from ``rng`` (``pba-bench-eval --sample``);
    - ``values``: ``"module:function"``, ``function(run, result) -> array``: a tabular learner's
      value of each observation (its policy map's colours); None: not tabular;
    - ``fingerprint(cfg) -> str | None``: what identifies the learner's code beyond its numerics
      version (a user's module's SHA-256), recorded in the run record and compared on resume;
    - ``prefix_reruns``: a run's first K episodes do not depend on its episode budget, so
      ``pba-bench-rerun --episodes K`` can check them (False: a schedule spans the budget, as DQN's
      epsilon does);
    - ``step_budget``: it can train for ``max_env_steps`` env steps instead of ``episodes`` episodes.
    """

    name: str
    schema: type
    trainer: str
    observations: tuple[str, ...]
    actions: tuple[str, ...]
    schemes: tuple[str, ...]
    numerics_version: int = 1
    reproducible_on: str = EVERY_CPU
    schema_name: str = ""
    validate: Callable[[Any], None] = no_checks
    batch_trainer: str | None = None
    batchable_keys: tuple[str, ...] = ("seed",)
    tunable_keys: tuple[str, ...] = ()
    tasks: tuple[str, ...] = ("train",)
    lookback_starts: tuple[str, ...] = ("zero",)
    terminal_potential_tasks: tuple[str, ...] = ()
    greedy: str | None = None
    sampler: str | None = None
    values: str | None = None
    fingerprint: Callable[[Any], str | None] | None = None
    prefix_reruns: bool = True
    step_budget: bool = False

    @property
    def lockstep(self) -> bool:
        """Packed runs of this learner train together in one call (``batch_trainer``)."""
        return self.batch_trainer is not None

    def train(self, run, on_progress: Callable[[int], None] | None = None):
        """Train one ``Run``; its ``RunResult``."""
        return load(self.trainer)(run, on_progress)

    def train_batch(self, runs: list, on_progress: Callable[[int], None] | None = None) -> list:
        """Train packed ``Run``s in lockstep (``batch_trainer``); one ``RunResult`` each."""
        return load(self.batch_trainer)(runs, on_progress)

    def greedy_policy(self, run, result) -> tuple[Callable, Callable] | None:
        """(act, for_env): the deterministic policy of a finished run's parameters (``greedy``), or None."""
        return load(self.greedy)(run, result) if self.greedy else None

    def sampled_policy(self, run, result, rng) -> tuple[Callable, Callable] | None:
        """(act, for_env): the stochastic policy of a finished run's parameters (``sampler``), or None."""
        return load(self.sampler)(run, result, rng) if self.sampler else None

    def state_values(self, run, result):
        """A tabular learner's value per observation (``values``), or None."""
        return load(self.values)(run, result) if self.values else None


def load(path: str) -> Callable:
    """The function ``module:function`` names (imported on first use)."""
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


def _validate_ac_tabular(cfg) -> None:
    require(cfg.algo.actor_update in config.ACTOR_UPDATES, "algo.actor_update", cfg.algo.actor_update,
            f"one of {list(config.ACTOR_UPDATES)}")


def _validate_soft_q(cfg) -> None:
    require(cfg.algo.gamma < 1.0, "algo.gamma", cfg.algo.gamma,
            "< 1 for soft_q (with gamma = 1 the entropy bonus can make soft values grow without bound: on "
            "the gridworld alpha*ln 5 per step outweighs the -0.05 step cost)")
    require(finite(cfg.algo.alpha) and cfg.algo.alpha > 0, "algo.alpha", cfg.algo.alpha, "a finite temperature > 0")
    require(cfg.algo.lr <= 1.0, "algo.lr", cfg.algo.lr, "a learning rate in (0, 1]")
    require(cfg.algo.q_init in ("zero", "potential"), "algo.q_init", cfg.algo.q_init, "zero or potential")
    load("pba_bench.trainers.soft_q:check_q_init")(cfg)


def _validate_td_control(cfg) -> None:
    a = cfg.algo
    require(a.lr <= 1.0, "algo.lr", a.lr, "a learning rate in (0, 1]")
    require(a.exploration in config.EXPLORATIONS, "algo.exploration", a.exploration, f"one of {list(config.EXPLORATIONS)}")
    for key in ("epsilon", "epsilon_final"):
        require(finite(a[key]) and 0.0 <= a[key] <= 1.0, f"algo.{key}", a[key], "a probability in [0, 1]")
    require(finite(a.temperature) and a.temperature > 0, "algo.temperature", a.temperature, "a finite temperature > 0")
    require(a.q_init in config.Q_INITS, "algo.q_init", a.q_init, f"one of {list(config.Q_INITS)}")
    load("pba_bench.trainers.td_control:check_q_init")(cfg)


AC_NN_CHOICES = {"activation": config.ACTIVATIONS, "init": config.INITS, "input_scaling": config.INPUT_SCALINGS,
                 "truncation": config.TRUNCATIONS, "log_prob": config.LOG_PROBS, "adam": config.ADAMS,
                 "critic_loss": config.CRITIC_LOSSES}


def _validate_ac_nn(cfg) -> None:
    a = cfg.algo
    for key in ("hidden", "actor_hidden", "critic_hidden"):
        sizes = a[key]
        if sizes is None and key != "hidden":
            continue
        require(sizes is not None and len(sizes) >= 1 and all(h >= 1 for h in sizes), f"algo.{key}",
                None if sizes is None else list(sizes),
                "a list of layer sizes, each >= 1" + ("" if key == "hidden" else " (null: algo.hidden)"))
    require(a.dtype in ("float32", "float64"), "algo.dtype", a.dtype, "float32 or float64")
    for key, allowed in AC_NN_CHOICES.items():
        require(a[key] in allowed, f"algo.{key}", a[key], f"one of {list(allowed)}")
    if a.input_scaling == "standardize" or a.log_prob == "clipped_density":  # the only two that read the spaces
        load("pba_bench.trainers.ac_nn:check_spaces_for_options")(cfg)


NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "epsilon", "gamma")  # VecNormalize's
SB3_CLASSES = {"sb3_a2c": "A2C", "sb3_ppo": "PPO", "sb3_dqn": "DQN"}  # algo name -> stable_baselines3 class
# SB3 learners that take look-ahead advice by biased action selection: algo name -> their advised class.
SB3_ADVISED = {"sb3_dqn": "pba_bench.trainers.sb3_advice:AdvisedDQN"}


def _validate_sb3(cfg) -> None:
    algo = cfg.algo.name
    require(importlib.util.find_spec("stable_baselines3") is not None, "algo", algo,
            "it needs Stable-Baselines3: pip install -e \".[sb3]\"")
    import stable_baselines3

    cls = getattr(stable_baselines3, SB3_CLASSES[algo])
    require(cfg.algo.policy in cls.policy_aliases, "algo.policy", cfg.algo.policy,
            f"one of {', '.join(sorted(cls.policy_aliases))}")
    require(cfg.algo.preset in zoo.PRESETS, "algo.preset", cfg.algo.preset, f"one of {list(zoo.PRESETS)}")
    require(isinstance(cfg.algo.n_envs, int) and cfg.algo.n_envs >= 1, "algo.n_envs", cfg.algo.n_envs, "an integer >= 1")
    normalize = cfg.algo.normalize
    require(isinstance(normalize, bool) or (isinstance(normalize, dict) and set(normalize) <= set(NORMALIZE_KEYS)),
            "algo.normalize", normalize, f"true, false or a mapping of VecNormalize's {', '.join(NORMALIZE_KEYS)}")
    hyper = config.data(cfg.algo.hyperparams)
    reserved = sorted({"policy", "env", "gamma", "seed", "device", "n_envs", "normalize", "n_timesteps"} & hyper.keys())
    if reserved:
        require(False, f"algo.hyperparams.{reserved[0]}", hyper[reserved[0]],
                "policy, gamma, n_envs, normalize, seed and device are set by algo.policy, algo.gamma, algo.n_envs, "
                "algo.normalize, seed and the CPU; n_timesteps by max_env_steps or budget=zoo")
    require(cfg.scheme.name != "ahead" or int(hyper.get("n_steps", 1)) == 1, "algo.hyperparams.n_steps",
            hyper.get("n_steps"), "1 with scheme=ahead (the look-ahead target is a one-step target)")
    budget = cfg.get("max_env_steps")
    require(budget is None or budget % cfg.algo.n_envs == 0, "max_env_steps", budget,
            f"a multiple of algo.n_envs={cfg.algo.n_envs} (each VecEnv step steps every env)")
    require(cfg.scheme.name != "ahead" or cfg.algo.n_envs == 1, "algo.n_envs", cfg.algo.n_envs,
            "1 with scheme=ahead (biased action selection shapes one env's transitions)")
    zoo.constructor_kwargs(hyper)  # lin_ schedules and policy_kwargs strings, checked before any work
    try:
        inspect.signature(cls).bind(cfg.algo.policy, None, **hyper)
    except TypeError as exc:
        raise ConfigError(f"algo.hyperparams={hyper} is not allowed: {cls.__name__} says {exc}") from None


ANY = ("Box", "Discrete")
FINITE = ("Discrete",)
EVERY_SPACE = ("any",)  # a learner that reads the spaces itself (algo=external)


def fits(space, kinds: tuple[str, ...]) -> bool:
    """Whether a gymnasium space is of one of ``kinds`` (``EVERY_SPACE``: any space)."""
    return kinds == EVERY_SPACE or type(space).__name__ in kinds


def _external(name: str) -> Callable:
    """A function of ``pba_bench.trainers.external``, imported when first called (it imports gymnasium)."""
    return lambda cfg: load(f"pba_bench.trainers.external:{name}")(cfg)


# Keys in which lockstep members may differ: each agent has its own seed, scheme, potential and rates.
AC_NN_BATCHABLE = ("seed", "scheme.name", "scheme.potential", "scheme.state_potential", "scheme.action_potential",
                   "scheme.potential_kwargs.*", "algo.lr_actor", "algo.lr_critic", "algo.init", "algo.input_scaling",
                   "algo.truncation", "algo.log_prob", "algo.lookback_addback", "algo.adam", "algo.critic_loss")
_SB3 = dict(schema=config.Sb3Config, schema_name="sb3_schema", trainer="pba_bench.trainers.sb3:train_run",
            observations=ANY, actions=ANY, schemes=("none", "pbrs", "back"), reproducible_on=ITS_CPU,
            validate=_validate_sb3, greedy="pba_bench.trainers.sb3:greedy", sampler="pba_bench.trainers.sb3:sampler",
            step_budget=True)

_TD_CONTROL = dict(schema=config.TdControlConfig, schema_name="td_control_schema",
                   trainer="pba_bench.trainers.td_control:train_run", observations=FINITE, actions=FINITE,
                   schemes=ALL_SCHEMES + ADVICE_SCHEMES, validate=_validate_td_control, tunable_keys=("algo.lr",),
                   tasks=("train", "wiewiora_equivalence"), greedy="pba_bench.trainers.td_control:greedy",
                   sampler="pba_bench.trainers.td_control:sampler", values="pba_bench.trainers.td_control:values")

ALGOS: dict[str, AlgoSpec] = {spec.name: spec for spec in (
    AlgoSpec("ac_tabular", config.AcTabularConfig, "pba_bench.trainers.ac_tabular:train_run", FINITE, FINITE,
             ALL_SCHEMES, validate=_validate_ac_tabular, tunable_keys=("algo.lr_actor", "algo.lr_critic"),
             lookback_starts=("zero", "start_up"), terminal_potential_tasks=("train",),
             greedy="pba_bench.trainers.ac_tabular:greedy", sampler="pba_bench.trainers.ac_tabular:sampler",
             values="pba_bench.trainers.ac_tabular:values"),
    AlgoSpec("soft_q", config.SoftQConfig, "pba_bench.trainers.soft_q:train_run", FINITE, FINITE, ("none", "pbrs"),
             validate=_validate_soft_q, tunable_keys=("algo.lr", "algo.alpha"),
             tasks=("train", "soft_q_equivalence"), terminal_potential_tasks=("soft_q_equivalence",),
             greedy="pba_bench.trainers.soft_q:greedy", sampler="pba_bench.trainers.soft_q:sampler",
             values="pba_bench.trainers.soft_q:values"),
    AlgoSpec("q_learning", **_TD_CONTROL),
    AlgoSpec("sarsa", **_TD_CONTROL),
    AlgoSpec("ac_nn", config.AcNNConfig, "pba_bench.trainers.ac_nn:train_run", ANY, ANY, ALL_SCHEMES,
             numerics_version=2, validate=_validate_ac_nn, batch_trainer="pba_bench.trainers.ac_nn:train_batch_runs",
             batchable_keys=AC_NN_BATCHABLE, tunable_keys=("algo.lr_actor", "algo.lr_critic"),
             greedy="pba_bench.trainers.ac_nn:greedy", sampler="pba_bench.trainers.ac_nn:sampler"),
    AlgoSpec("sb3_a2c", **_SB3),
    AlgoSpec("sb3_ppo", **_SB3),
    # DQN's epsilon decays over exploration_fraction of total_timesteps (episodes x the time limit)
    AlgoSpec("sb3_dqn", **{**_SB3, "actions": FINITE, "schemes": ALL_SCHEMES, "prefix_reruns": False}),
    # A user's own training function (docs/trainers.md#your-own-learner); its numbers are its own,
    # so a rerun promises what one on the CPU that made it can (a user's torch, say, may differ by CPU).
    AlgoSpec("external", config.ExternalConfig, "pba_bench.trainers.external:train_run", EVERY_SPACE, EVERY_SPACE,
             ALL_SCHEMES, reproducible_on=ITS_CPU, validate=_external("validate"),
             fingerprint=_external("fingerprint")),
)}


def spec(name: str) -> AlgoSpec:
    """The spec of ``algo=<name>``; ``ConfigError`` naming the allowed names otherwise."""
    try:
        return ALGOS[name]
    except KeyError:
        raise ConfigError(f"algo={name} is not a known algo; allowed: {', '.join(ALGOS)}") from None


def register_schemas() -> None:
    """Store every learner's schema in Hydra's ConfigStore as ``algo/<schema_name>``."""
    from hydra.core.config_store import ConfigStore

    for algo in ALGOS.values():
        ConfigStore.instance().store(group="algo", name=algo.schema_name or f"{algo.name}_schema", node=algo.schema)


def validate(cfg) -> None:
    """The algo's part of a run's validation (after the schema, the env and the spaces): the
    rules every learner shares, then its own (``AlgoSpec.validate``)."""
    algo = spec(cfg.algo.name)
    require(cfg.scheme.name in algo.schemes, "scheme", cfg.scheme.name, f"algo={algo.name} supports {list(algo.schemes)}")
    require(cfg.task in (*algo.tasks, "exact"), "algo", algo.name,
            " or ".join(n for n, s in ALGOS.items() if cfg.task in s.tasks) + f" for experiment={cfg.task}")
    require(0.0 < cfg.algo.gamma <= 1.0, "algo.gamma", cfg.algo.gamma, "0 < gamma <= 1")
    for key in LEARNING_RATES:
        if key in cfg.algo:
            require(finite(cfg.algo[key]) and cfg.algo[key] > 0, f"algo.{key}", cfg.algo[key], "a finite learning rate > 0")
    takers = [f"algo={n}" if task == "train" else f"experiment={task}"
              for n, s in ALGOS.items() for task in s.terminal_potential_tasks]
    require(cfg.scheme.terminal_potential == 0.0 or cfg.task in algo.terminal_potential_tasks,
            "scheme.terminal_potential", cfg.scheme.terminal_potential,
            f"0 (a non-zero terminal potential is only for {' and '.join(takers)})")
    starters = [n for n, s in ALGOS.items() if "start_up" in s.lookback_starts]
    require(cfg.scheme.lookback_start in algo.lookback_starts, "scheme.lookback_start", cfg.scheme.lookback_start,
            f"zero unless algo={' or '.join(starters)} (start_up is the gridworld's phi(start, up))")
    budgeted = [n for n, s in ALGOS.items() if s.step_budget]
    require(cfg.max_env_steps is None or algo.step_budget, "max_env_steps", cfg.max_env_steps,
            f"null for algo={algo.name} (a step budget is for algo={' or algo='.join(budgeted)})")
    require(cfg.get("eval_every_steps", 0) == 0 or algo.step_budget, "eval_every_steps", cfg.get("eval_every_steps"),
            f"0 for algo={algo.name} (evaluation points by env steps are for algo={' or algo='.join(budgeted)}; "
            "eval_every counts episodes)")
    require(cfg.budget == "episodes" or algo.step_budget, "budget", cfg.budget,
            f"episodes for algo={algo.name} (budget=zoo is for algo={' or algo='.join(budgeted)})")
    algo.validate(cfg)
