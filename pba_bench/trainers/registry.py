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

import importlib.util
import inspect
from collections.abc import Callable

from pba_bench import config, schemes, zoo
from pba_bench.config import Plain, finite, require
from pba_bench.errors import ConfigError
from pba_bench.trainers import ac_tabular, soft_q, td_control
from pba_bench.trainers.spec import (ANY, EVERY_CPU, EVERY_SPACE, FINITE, ITS_CPU, AlgoSpec, fits, load,  # noqa: F401
                                     no_checks)

LEARNING_RATES = ("lr_actor", "lr_critic", "lr")


AC_NN_CHOICES = {"activation": config.ACTIVATIONS, "init": config.INITS, "input_scaling": config.INPUT_SCALINGS,
                 "truncation": config.TRUNCATIONS, "log_prob": config.LOG_PROBS, "adam": config.ADAMS,
                 "critic_loss": config.CRITIC_LOSSES}


def _validate_ac_nn(cfg: Plain) -> None:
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


def _validate_sb3(cfg: Plain) -> None:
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
    by_learner = schemes.by_learner(cfg.scheme.name)  # biased action selection (sb3_dqn's ahead)
    require(not by_learner or int(hyper.get("n_steps", 1)) == 1, "algo.hyperparams.n_steps",
            hyper.get("n_steps"), f"1 with scheme={cfg.scheme.name} (the look-ahead target is a one-step target)")
    budget = cfg.get("max_env_steps")
    require(budget is None or budget % cfg.algo.n_envs == 0, "max_env_steps", budget,
            f"a multiple of algo.n_envs={cfg.algo.n_envs} (each VecEnv step steps every env)")
    require(not by_learner or cfg.algo.n_envs == 1, "algo.n_envs", cfg.algo.n_envs,
            f"1 with scheme={cfg.scheme.name} (biased action selection shapes one env's transitions)")
    zoo.constructor_kwargs(hyper)  # lin_ schedules and policy_kwargs strings, checked before any work
    try:
        inspect.signature(cls).bind(cfg.algo.policy, None, **hyper)
    except TypeError as exc:
        raise ConfigError(f"algo.hyperparams={hyper} is not allowed: {cls.__name__} says {exc}") from None


def _external(name: str) -> Callable:
    """A function of ``pba_bench.trainers.external``, imported when first called (it imports gymnasium)."""
    return lambda cfg: load(f"pba_bench.trainers.external:{name}")(cfg)


# Keys in which lockstep members may differ: each agent has its own seed, scheme, potential and rates.
AC_NN_BATCHABLE = ("seed", "scheme.name", "scheme.potential", "scheme.state_potential", "scheme.action_potential",
                   "scheme.potential_kwargs.*", "algo.lr_actor", "algo.lr_critic", "algo.init", "algo.input_scaling",
                   "algo.truncation", "algo.log_prob", "algo.lookback_addback", "algo.adam", "algo.critic_loss")
_SB3 = dict(schema=config.Sb3Config, schema_name="sb3_schema", trainer="pba_bench.trainers.sb3:train_run",
            observations=ANY, actions=ANY, schemes=schemes.WRAPPABLE, reproducible_on=ITS_CPU,
            validate=_validate_sb3, greedy="pba_bench.trainers.sb3:greedy", sampler="pba_bench.trainers.sb3:sampler",
            step_budget=True)

ALGOS: dict[str, AlgoSpec] = {spec.name: spec for spec in (
    *ac_tabular.SPECS,
    *soft_q.SPECS,
    *td_control.SPECS,
    AlgoSpec("ac_nn", config.AcNNConfig, "pba_bench.trainers.ac_nn:train_run", ANY, ANY, schemes.FIXED,
             numerics_version=2, validate=_validate_ac_nn, batch_trainer="pba_bench.trainers.ac_nn:train_batch_runs",
             batchable_keys=AC_NN_BATCHABLE, tunable_keys=("algo.lr_actor", "algo.lr_critic"),
             greedy="pba_bench.trainers.ac_nn:greedy", sampler="pba_bench.trainers.ac_nn:sampler"),
    AlgoSpec("sb3_a2c", **_SB3),
    AlgoSpec("sb3_ppo", **_SB3),
    # DQN's epsilon decays over exploration_fraction of total_timesteps (episodes x the time limit)
    AlgoSpec("sb3_dqn", **{**_SB3, "actions": FINITE, "schemes": schemes.FIXED, "prefix_reruns": False}),
    # A user's own training function (docs/trainers.md#your-own-learner); its numbers are its own,
    # so a rerun promises what one on the CPU that made it can (a user's torch, say, may differ by CPU).
    AlgoSpec("external", config.ExternalConfig, "pba_bench.trainers.external:train_run", EVERY_SPACE, EVERY_SPACE,
             schemes.FIXED, reproducible_on=ITS_CPU, validate=_external("validate")),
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


def validate(cfg: Plain) -> None:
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
