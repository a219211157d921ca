"""Config schemas (dataclasses), their ConfigStore registration, and validation.

Each YAML file in ``conf/<group>/`` names its schema in its defaults list, so Hydra type-checks
it; ``validate`` then checks ranges and cross-group compatibility and raises ``ConfigError``
with one line naming the key, the value and what is allowed. Turning a valid config into
objects, and reading recorded configs, is ``pba_bench.build``'s job.

A key added later must have a schema default that reproduces the behaviour from before it
existed: recorded configs that lack it are read with that default (``build.upgrade_recorded``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING, DictConfig, ListConfig, OmegaConf

from pba_bench import potentials
from pba_bench.errors import ConfigError


@dataclass
class SchemeConfig:
    name: str = "none"
    # pkg.module:function, (obs, info) -> float for pbrs, (obs, action, info) -> float for
    # ahead/back; the configs default to the paper's (pba_bench.paper_potentials). Unused by none.
    potential: str | None = None
    potential_kwargs: dict[str, Any] = field(default_factory=dict)  # keyword arguments of it
    # Potential of terminal states. 0 is the convention the invariance results need; the soft-Q
    # Prop. 2 experiment accepts another value, to show what breaks without it, and ac_tabular,
    # for PBRS, to run the authors' code (phi(goal) = 20).
    terminal_potential: float = 0.0
    # The default potential of each kind, which the scheme configs' `potential` points to: one
    # override per kind lets one multirun cover all four schemes with potentials of one's own.
    # Their defaults are the env's built-in potentials (env.state_potential / env.action_potential;
    # null for env=gym, which then needs these keys set for a shaping scheme).
    state_potential: str | None = "${env.state_potential}"
    action_potential: str | None = "${env.action_potential}"
    lookback_start: str = "zero"  # phi(s_-1, a_-1) at a first step: zero | start_up (ac_tabular on the gridworld)


@dataclass
class AcTabularConfig:
    name: str = "ac_tabular"
    lr_actor: float = 0.2
    lr_critic: float = 0.001
    gamma: float = 1.0
    actor_update: str = "softmax"  # softmax (the policy gradient of every action) | taken_action


@dataclass
class SoftQConfig:
    name: str = "soft_q"
    alpha: float = 1.0  # temperature
    gamma: float = 0.99  # < 1: with gamma = 1 the entropy bonus makes soft values unbounded
    lr: float = 0.1  # lambda in eq. 11
    q_init: str = "zero"  # zero | potential (Q0 + phi(s), Prop. 2)


@dataclass
class AcNNConfig:
    name: str = "ac_nn"
    lr_actor: float = 1e-5  # paper
    lr_critic: float = 5.6e-4  # paper
    gamma: float = 0.99  # paper
    hidden: list[int] = field(default_factory=lambda: [64, 64])
    dtype: str = "float32"  # float64 for the equivalence tests


@dataclass
class Sb3Config:
    name: str = "sb3_a2c"  # sb3_a2c | sb3_ppo
    gamma: float = 0.99  # SB3's default; also the shaping wrappers' gamma
    policy: str = "MlpPolicy"
    hyperparams: dict[str, Any] = field(default_factory=dict)  # more SB3 constructor arguments


SB3_CLASSES = {"sb3_a2c": "A2C", "sb3_ppo": "PPO"}  # algo name -> stable_baselines3 class

TASKS = ("train", "soft_q_equivalence", "exact")
SETTINGS = ("paper_text", "authors_code")  # conf/setting/*.yaml
ACTOR_UPDATES = ("softmax", "taken_action")
LOOKBACK_STARTS = ("zero", "start_up")
# One seed range for every trainer: numpy's legacy seeding, which Stable-Baselines3 uses, takes 32
# bits (default_rng, torch.manual_seed and gymnasium take more, none takes a negative seed).
SEED_MAX = 2**32 - 1


@dataclass
class Config:
    env: Any = MISSING
    scheme: SchemeConfig = field(default_factory=SchemeConfig)
    algo: Any = MISSING
    seed: int = 0
    episodes: int = MISSING
    name: str = "default"
    progress: bool = True
    task: str = "train"  # train | soft_q_equivalence | exact (set by conf/experiment/*)
    resume: bool = True  # a sweep skips runs that are already complete
    batch_size: int = 40  # a sweep packs up to this many compatible runs into one job
    batch_spec: str | None = None  # set by the sweeper on a packed job: the file listing its runs
    setting: str = "paper_text"  # set by conf/setting/*: paper_text | authors_code (recorded, for reports)
    eval_every: int = 0  # evaluation episodes after every this many training episodes and the last (0: none)
    eval_episodes: int = 10  # episodes per evaluation point, greedy / mean action (eval.csv)


ALGO_SCHEMAS = {"ac_tabular": AcTabularConfig, "soft_q": SoftQConfig, "ac_nn": AcNNConfig,
                "sb3_a2c": Sb3Config, "sb3_ppo": Sb3Config}
# The spaces each algo can train on (observation kinds, action kinds), and the schemes it implements
# (PBA with soft-Q is not in the paper). Stable-Baselines3 learners get shaping from reward
# wrappers, and look-ahead PBA cannot be one.
ALGO_SPACES = {"ac_tabular": (("Discrete",), ("Discrete",)), "soft_q": (("Discrete",), ("Discrete",)),
               "ac_nn": (("Box", "Discrete"), ("Box", "Discrete")),
               "sb3_a2c": (("Box", "Discrete"), ("Box", "Discrete")), "sb3_ppo": (("Box", "Discrete"), ("Box", "Discrete"))}
ALGO_SCHEMES = {"ac_tabular": ("none", "pbrs", "ahead", "back"), "soft_q": ("none", "pbrs"),
                "ac_nn": ("none", "pbrs", "ahead", "back"), "sb3_a2c": ("none", "pbrs", "back"),
                "sb3_ppo": ("none", "pbrs", "back")}


def register_configs() -> None:
    """Store the core schemas in Hydra's ConfigStore under ``<group>/<name>_schema`` (the env
    schemas live with their envs: ``pba_bench.envs.registry.register_schemas``)."""
    from hydra.core.config_store import ConfigStore

    cs = ConfigStore.instance()
    cs.store(name="pba_config_schema", node=Config)
    for name, node in ALGO_SCHEMAS.items():
        if not name.startswith("sb3_"):
            cs.store(group="algo", name=f"{name}_schema", node=node)
    cs.store(group="algo", name="sb3_schema", node=Sb3Config)  # one schema for both SB3 learners
    cs.store(group="scheme", name="scheme_schema", node=SchemeConfig)


def finite(value: Any) -> bool:
    """A finite int or float."""
    return isinstance(value, (int, float)) and math.isfinite(value)


class Plain(dict):
    """A resolved config as nested dicts that also read as attributes (``cfg.algo.name``): what the
    checks read. OmegaConf's node access costs microseconds a key, and a sweep checks every run
    twice (the sweeper, then the job)."""

    def __getattr__(self, key: str) -> Any:
        try:
            return self[key]
        except KeyError:
            raise AttributeError(key) from None


def plain(cfg: DictConfig | dict) -> Plain:
    """``cfg`` resolved, as ``Plain`` dicts (lists stay lists)."""
    if isinstance(cfg, Plain):
        return cfg
    data = OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else cfg

    def wrap(value: Any) -> Any:
        if isinstance(value, dict):
            return Plain({k: wrap(v) for k, v in value.items()})
        if isinstance(value, list):
            return [wrap(v) for v in value]
        return value

    return wrap(data)


def data(node: Any) -> Any:
    """Plain data of a config node: a resolved container of an OmegaConf node, the node itself otherwise."""
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, (DictConfig, ListConfig)) else node


def require(ok: bool, key: str, value: Any, allowed: str) -> None:
    """``ConfigError`` "key=value is not allowed: allowed" unless ``ok``."""
    if not ok:
        raise ConfigError(f"{key}={value} is not allowed: {allowed}")


def validate(cfg: DictConfig) -> None:
    """Raise ``ConfigError`` for the first out-of-range or incompatible value of a composed config's
    own keys; its env's keys and the algo's spaces are checked by ``pba_bench.build.check``."""
    algo, env, scheme = cfg.algo.name, cfg.env.name, cfg.scheme.name
    require(cfg.task in TASKS, "task", cfg.task, f"one of {list(TASKS)}")
    require(0 <= cfg.seed <= SEED_MAX, "seed", cfg.seed, f"an integer in [0, {SEED_MAX}] (numpy's legacy "
             "seeding, which Stable-Baselines3 uses, takes 32 bits)")
    require(scheme in ALGO_SCHEMES[algo], "scheme", scheme, f"algo={algo} supports {list(ALGO_SCHEMES[algo])}")
    require(cfg.episodes >= 1, "episodes", cfg.episodes, "an integer >= 1")
    require(cfg.batch_size >= 1, "batch_size", cfg.batch_size, "an integer >= 1")
    require(cfg.eval_every >= 0, "eval_every", cfg.eval_every, "an integer >= 0 (0: no evaluation episodes)")
    require(cfg.eval_episodes >= 1, "eval_episodes", cfg.eval_episodes, "an integer >= 1")
    require(0.0 < cfg.algo.gamma <= 1.0, "algo.gamma", cfg.algo.gamma, "0 < gamma <= 1")
    for key in ("lr_actor", "lr_critic", "lr"):
        if key in cfg.algo:
            require(finite(cfg.algo[key]) and cfg.algo[key] > 0, f"algo.{key}", cfg.algo[key],
                     "a finite learning rate > 0")
    if algo == "soft_q":
        require(cfg.algo.gamma < 1.0, "algo.gamma", cfg.algo.gamma,
                 "< 1 for soft_q (with gamma = 1 the entropy bonus can make soft values grow without bound: on "
                 "the gridworld alpha*ln 5 per step outweighs the -0.05 step cost)")
        require(finite(cfg.algo.alpha) and cfg.algo.alpha > 0, "algo.alpha", cfg.algo.alpha,
                 "a finite temperature > 0")
        require(cfg.algo.lr <= 1.0, "algo.lr", cfg.algo.lr, "a learning rate in (0, 1]")
        require(cfg.algo.q_init in ("zero", "potential"), "algo.q_init", cfg.algo.q_init, "zero or potential")
    if algo == "ac_nn":
        require(all(h >= 1 for h in cfg.algo.hidden) and len(cfg.algo.hidden) >= 1, "algo.hidden",
                 list(cfg.algo.hidden), "a list of layer sizes, each >= 1")
        require(cfg.algo.dtype in ("float32", "float64"), "algo.dtype", cfg.algo.dtype, "float32 or float64")
    if algo.startswith("sb3_"):
        _validate_sb3(cfg)
    potentials.from_config(cfg.scheme, env)  # imports and checks scheme.potential
    require(finite(cfg.scheme.terminal_potential), "scheme.terminal_potential", cfg.scheme.terminal_potential,
             "a finite number")
    require(cfg.scheme.terminal_potential == 0.0 or cfg.task == "soft_q_equivalence"
             or (algo == "ac_tabular" and cfg.task == "train"), "scheme.terminal_potential",
             cfg.scheme.terminal_potential, "0 (a non-zero terminal potential is only for algo=ac_tabular "
             "and experiment=soft_q_equivalence)")
    require(cfg.scheme.lookback_start in LOOKBACK_STARTS, "scheme.lookback_start", cfg.scheme.lookback_start,
             f"one of {list(LOOKBACK_STARTS)}")
    require(cfg.scheme.lookback_start == "zero" or algo == "ac_tabular", "scheme.lookback_start",
             cfg.scheme.lookback_start, "zero unless algo=ac_tabular (start_up is the gridworld's phi(start, up))")
    require(cfg.task != "soft_q_equivalence" or algo == "soft_q", "algo", algo, "soft_q for experiment=soft_q_equivalence")
    require(cfg.setting in SETTINGS, "setting", cfg.setting, f"one of {list(SETTINGS)}")
    if algo == "ac_tabular":
        require(cfg.algo.actor_update in ACTOR_UPDATES, "algo.actor_update", cfg.algo.actor_update,
                 f"one of {list(ACTOR_UPDATES)}")


def _validate_sb3(cfg: DictConfig) -> None:
    import importlib.util
    import inspect

    algo = cfg.algo.name
    require(importlib.util.find_spec("stable_baselines3") is not None, "algo", algo,
             "it needs Stable-Baselines3: pip install -e \".[sb3]\"")
    import stable_baselines3

    cls = getattr(stable_baselines3, SB3_CLASSES[algo])
    require(cfg.algo.policy in cls.policy_aliases, "algo.policy", cfg.algo.policy,
             f"one of {', '.join(sorted(cls.policy_aliases))}")
    hyper = data(cfg.algo.hyperparams)
    reserved = sorted({"policy", "env", "gamma", "seed", "device"} & hyper.keys())
    if reserved:
        require(False, f"algo.hyperparams.{reserved[0]}", hyper[reserved[0]],
                 "policy, gamma, seed and device are set by algo.policy, algo.gamma, seed and the CPU")
    try:
        inspect.signature(cls).bind(cfg.algo.policy, None, **hyper)
    except TypeError as exc:
        raise ConfigError(f"algo.hyperparams={hyper} is not allowed: {cls.__name__} says {exc}") from None


# Launcher keys (hydra.launcher.<key>) pba-bench checks before a sweep launches anything: the
# launchers themselves fail late, with tracebacks, on these.
def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _positive_int_or_null(v: Any) -> bool:  # null: the launcher's own default
    return v is None or (_is_int(v) and v >= 1)


LAUNCHER_RULES = {
    "n_jobs": (lambda v: _is_int(v) and v != 0, "a number of workers other than 0 (-1: one per core)"),
    "timeout_min": (_positive_int_or_null, "an integer >= 1, or null"),
    "cpus_per_task": (_positive_int_or_null, "an integer >= 1, or null"),
    "nodes": (_positive_int_or_null, "an integer >= 1, or null"),
    "tasks_per_node": (_positive_int_or_null, "an integer >= 1, or null"),
    "array_parallelism": (_positive_int_or_null, "an integer >= 1, or null"),
    "mem_gb": (lambda v: v is None or (finite(v) and v > 0), "a memory size > 0, or null"),
}


def validate_sweep(hydra_cfg: DictConfig) -> None:
    """``ConfigError`` for an out-of-range launcher or sweeper setting of a multirun's ``hydra`` node."""
    launcher = hydra_cfg.get("launcher") or {}
    for key, (ok, allowed) in LAUNCHER_RULES.items():
        if key in launcher:
            require(ok(launcher[key]), f"hydra.launcher.{key}", launcher[key], allowed)
    size = (hydra_cfg.get("sweeper") or {}).get("max_batch_size")
    require(_positive_int_or_null(size), "hydra.sweeper.max_batch_size", size, "an integer >= 1, or null")
