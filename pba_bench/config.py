"""Config schemas (dataclasses), their ConfigStore registration, and validation.

Each YAML file in ``conf/<group>/`` names its schema in its defaults list, so Hydra type-checks
it; ``validate`` then checks ranges and cross-group compatibility and raises ``ConfigError``
with one line naming the key, the value and what is allowed. Turning a valid config into
objects, and reading recorded configs, is ``pba_bench.build``'s job.

A key added later must have a schema default that reproduces the behaviour from before it
existed: recorded configs that lack it are read with that default (``build.upgrade_recorded``).
The schemas are the one source of every default: a YAML file under ``conf/`` repeats a key only
with its schema's value (tests/test_config_defaults.py).
"""

from __future__ import annotations

import importlib.util
import math
import os
from pathlib import PurePosixPath
from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING, DictConfig, ListConfig, OmegaConf

from pba_bench import tasks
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
    # Advice from an arbitrary reward (scheme=dpba | pies, algo=q_learning | sarsa): R'(obs, action,
    # next_obs) -> float as pkg.module:function, the rate of the learned potential Phi, what DPBA acts
    # on (q: eq. 17 uncorrected; q_plus_phi: corrected) and PIES's episodes for xi to decay 1 -> 0.
    advice_reward: str | None = None
    advice_lr: float = 0.1
    acts_on: str = "q"
    xi_episodes: int = 100


@dataclass
class AcNNConfig:
    name: str = "ac_nn"
    lr_actor: float = 1e-5  # paper
    lr_critic: float = 5.6e-4  # paper
    gamma: float = 0.99  # paper
    hidden: list[int] = field(default_factory=lambda: [64, 64])
    dtype: str = "float32"  # float64 for the equivalence tests
    # Each way the authors' mountain-car notebook differs (docs/configuration.md#ac_nn); the
    # defaults are this trainer's behaviour from before the keys existed.
    actor_hidden: list[int] | None = None  # null: hidden
    critic_hidden: list[int] | None = None  # null: hidden
    activation: str = "tanh"  # tanh | elu | relu, between the layers of both networks
    init: str = "torch_default"  # torch_default | glorot_zero_bias
    input_scaling: str = "env"  # env (the env's fixed map) | standardize (mean and std of uniform draws of the box)
    truncation: str = "bootstrap"  # bootstrap | terminal: what a time-limit end does to the TD target
    log_prob: str = "unclipped"  # unclipped | clipped_density: log(density at the clipped action + 1e-5)
    lookback_addback: bool = False  # scheme=back: actor target delta + phi(s_-1, a_-1) / gamma
    adam: str = "torch"  # torch | tf: TF1's Adam (epsilon-hat form)
    critic_loss: str = "half_squared"  # half_squared (d = -delta grad V) | squared (the gradient of delta^2: twice it)

    @property
    def actor_sizes(self) -> tuple[int, ...]:
        """The policy's hidden layer sizes."""
        return tuple(self.hidden if self.actor_hidden is None else self.actor_hidden)

    @property
    def critic_sizes(self) -> tuple[int, ...]:
        """The value's hidden layer sizes."""
        return tuple(self.hidden if self.critic_hidden is None else self.critic_hidden)


@dataclass
class Sb3Config:
    name: str = "sb3_a2c"  # sb3_a2c | sb3_ppo | sb3_dqn
    gamma: float = 0.99  # SB3's default; also the shaping wrappers' gamma
    policy: str = "MlpPolicy"
    hyperparams: dict[str, Any] = field(default_factory=dict)  # more SB3 constructor arguments
    # sb3 (SB3's defaults) | zoo (the RL Zoo's entry for the env, written into these keys: pba_bench.zoo)
    preset: str = "sb3"
    n_envs: int = 1  # envs stepped together in one DummyVecEnv, each with its own shaping wrapper
    normalize: Any = False  # VecNormalize: false | true | a mapping of its arguments (norm_obs, norm_reward, ...)


@dataclass
class ExternalConfig:
    name: str = "external"
    train: str = MISSING  # pkg.module:function, train(env, *, seed, episodes, gamma, **hyperparams) (trainers/external.py)
    gamma: float = 0.99  # the shaping wrappers' discount, handed to the learner too
    hyperparams: dict[str, Any] = field(default_factory=dict)  # the learner's keyword arguments

SETTINGS = ("paper_text", "authors_code")  # conf/setting/*.yaml
# setting=authors_code: env -> the algo the authors' notebook for it trains (conf/setting/authors_code/<env>.yaml)
AUTHORS_CODE = {"puddle_jump": "ac_tabular", "mountain_car": "ac_nn"}


def authors_code_pairs() -> str:
    """The env x algo pairs setting=authors_code is defined for, as an error names them."""
    return " and ".join(f"env={env} algo={algo}" for env, algo in AUTHORS_CODE.items())
BUDGETS = ("episodes", "zoo")  # budget: `episodes` episodes | the RL Zoo entry's n_timesteps (pba_bench.zoo)
LOGGERS = ("none", "tensorboard")  # logger=: where per-episode scalars go besides the CSVs
ACTS_ON = ("q", "q_plus_phi")  # scheme.acts_on: DPBA uncorrected | corrected
LOOKBACK_STARTS = ("zero", "start_up")
# algo=ac_nn's options (the authors' mountain-car notebook: the second of each)
ACTIVATIONS = ("tanh", "elu", "relu")
INITS = ("torch_default", "glorot_zero_bias")
INPUT_SCALINGS = ("env", "standardize")
TRUNCATIONS = ("bootstrap", "terminal")
LOG_PROBS = ("unclipped", "clipped_density")
ADAMS = ("torch", "tf")
CRITIC_LOSSES = ("half_squared", "squared")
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
    task: str = "train"  # train | soft_q_equivalence | wiewiora_equivalence | exact (set by conf/experiment/*)
    resume: bool = True  # a sweep skips runs that are already complete
    batch_size: int = 40  # a sweep packs up to this many compatible runs into one job
    batch_spec: str | None = None  # set by the sweeper on a packed job: the file listing its runs
    setting: str = "paper_text"  # set by conf/setting/*: paper_text | authors_code (recorded, for reports)
    eval_every: int = 0  # evaluation episodes after every this many training episodes and the last (0: none)
    eval_episodes: int = 10  # episodes per evaluation point, greedy / mean action (eval.csv)
    eval_every_steps: int = 0  # step-budget learners: an evaluation point every this many env steps too (0: none)
    # What a run leaves beside its record (never part of its identity: sweep.NON_RESULT_KEYS).
    save_policy: bool = True  # the final policy (policy.npz, or SB3's model.zip) for pba-bench-eval
    save_every: int = 0  # > 0: also a policy snapshot every this many episodes (snapshots/<episode>/)
    logger: str = "none"  # none | tensorboard: every curve and diagnostics column as TensorBoard scalars
    diagnostics: bool = True  # diagnostics.csv: per-episode means of the updates' TD error, value, entropy, |F| ...
    # Step budgets (learners whose spec has step_budget): train max_env_steps env steps summed over
    # the envs instead of `episodes` episodes; budget=zoo sets it to the Zoo entry's n_timesteps.
    budget: str = "episodes"  # episodes | zoo
    max_env_steps: int | None = None


def register_configs() -> None:
    """Store the core schemas in Hydra's ConfigStore (the env and algo schemas are stored by their
    registries: ``pba_bench.envs.registry``, ``pba_bench.trainers.registry``)."""
    from hydra.core.config_store import ConfigStore

    cs = ConfigStore.instance()
    cs.store(name="pba_config_schema", node=Config)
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


def strings(data: Any) -> list[str]:
    """Every string value inside nested dicts and lists."""
    if isinstance(data, dict):
        return [t for v in data.values() for t in strings(v)]
    if isinstance(data, list):
        return [t for v in data for t in strings(v)]
    return [data] if isinstance(data, str) else []


def require(ok: bool, key: str, value: Any, allowed: str) -> None:
    """``ConfigError`` "key=value is not allowed: allowed" unless ``ok``."""
    if not ok:
        raise ConfigError(f"{key}={value} is not allowed: {allowed}")


EPISODE_BYTES = 256  # what one episode's curve row and bookkeeping take in memory, at most


def _memory_bytes() -> int:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 16 * 2**30


def max_episodes() -> int:
    """The largest ``episodes`` whose curve fits in this machine's memory (``EPISODE_BYTES`` each)."""
    return _memory_bytes() // EPISODE_BYTES


def safe_name(name: Any) -> bool:
    """Whether ``name`` keeps a sweep's folder inside ``outputs/sweeps/``: a non-empty relative path
    without a ``..`` part."""
    text = str(name)
    parts = PurePosixPath(text).parts
    return bool(text.strip()) and not text.startswith(("/", "~")) and ".." not in parts and parts != (".",) \
        and "\\" not in text


def validate(cfg: Plain) -> None:
    """Raise ``ConfigError`` for the first out-of-range value of a composed config's own keys, the
    ones every run has; the env's keys, the spaces, the algo's keys and the potentials are checked
    after it (``pba_bench.build.check``)."""
    require(cfg.task in tasks.NAMES, "task", cfg.task, f"one of {list(tasks.NAMES)}")
    require(0 <= cfg.seed <= SEED_MAX, "seed", cfg.seed, f"an integer in [0, {SEED_MAX}] (numpy's legacy "
             "seeding, which Stable-Baselines3 uses, takes 32 bits)")
    require(cfg.episodes >= 1, "episodes", cfg.episodes, "an integer >= 1")
    require(cfg.episodes <= max_episodes(), "episodes", cfg.episodes,
            f"an integer in [1, {max_episodes():,}] (a run keeps ~{EPISODE_BYTES} bytes per episode in memory; this "
            f"machine has {_memory_bytes() / 2**30:.0f} GiB)")
    require(safe_name(cfg.get("name", "default")), "name", cfg.get("name"),
            "a relative folder name under outputs/sweeps/ (not empty, not absolute, no '..' part)")
    require(cfg.batch_size >= 1, "batch_size", cfg.batch_size, "an integer >= 1")
    require(cfg.budget in BUDGETS, "budget", cfg.budget, f"one of {list(BUDGETS)}")
    require(cfg.max_env_steps is None or cfg.max_env_steps >= 1, "max_env_steps", cfg.max_env_steps,
            "an integer >= 1, or null (train `episodes` episodes)")
    require(cfg.eval_every >= 0, "eval_every", cfg.eval_every, "an integer >= 0 (0: no evaluation episodes)")
    require(cfg.get("eval_every_steps", 0) >= 0, "eval_every_steps", cfg.get("eval_every_steps"),
            "an integer >= 0 (0: no evaluation points by env steps)")
    require(cfg.eval_episodes >= 1, "eval_episodes", cfg.eval_episodes, "an integer >= 1")
    require(cfg.save_every >= 0, "save_every", cfg.save_every, "an integer >= 0 (0: no snapshots)")
    require(cfg.save_every == 0 or cfg.save_policy, "save_every", cfg.save_every, "0 with save_policy=false")
    require(cfg.logger in LOGGERS, "logger", cfg.logger, f"one of {list(LOGGERS)}")
    require(cfg.logger != "tensorboard" or importlib.util.find_spec("tensorboard") is not None, "logger", cfg.logger,
            "it needs TensorBoard: pip install -e \".[inspect]\"")
    require(cfg.setting in SETTINGS, "setting", cfg.setting, f"one of {list(SETTINGS)}")
    require(cfg.setting != "authors_code" or AUTHORS_CODE.get(cfg.env.name) == cfg.algo.name, "setting", cfg.setting,
            f"paper_text here: authors_code is defined for {authors_code_pairs()} only")
    require(finite(cfg.scheme.terminal_potential), "scheme.terminal_potential", cfg.scheme.terminal_potential,
             "a finite number")
    require(cfg.scheme.acts_on in ACTS_ON, "scheme.acts_on", cfg.scheme.acts_on, f"one of {list(ACTS_ON)}")
    require(finite(cfg.scheme.advice_lr) and cfg.scheme.advice_lr > 0, "scheme.advice_lr", cfg.scheme.advice_lr,
            "a finite learning rate > 0")
    require(cfg.scheme.xi_episodes >= 1, "scheme.xi_episodes", cfg.scheme.xi_episodes, "an integer >= 1")
    require(cfg.scheme.lookback_start in LOOKBACK_STARTS, "scheme.lookback_start", cfg.scheme.lookback_start,
             f"one of {list(LOOKBACK_STARTS)}")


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
