"""Config schemas (dataclasses), their ConfigStore registration, and validation.

Each YAML file in ``conf/<group>/`` names its schema in its defaults list, so Hydra type-checks
it; ``validate`` then checks ranges and cross-group compatibility and raises ``ConfigError``
with one line naming the key, the value and what is allowed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING, DictConfig, OmegaConf


class ConfigError(ValueError):
    """A config value is out of range or incompatible; the message is one line for the user."""


@dataclass
class PuddleJumpConfig:
    name: str = "puddle_jump"
    p_jump: float = 0.2
    alias: bool = True
    max_episode_steps: int = 500
    u0: float = 0.0  # phi_PBRS in rows 0-1
    u1: float = 0.1  # phi_PBRS elsewhere (must exceed u0)
    advice_high: float = 0.15  # phi_PBA of an action that brings the agent closer to the goal
    default_episodes: int = 300
    converge_window: int = 10  # trailing window of the convergence test
    converge_fraction: float = 0.95  # ... whose mean env_return must stay >= fraction * J*


@dataclass
class MountainCarConfig:
    name: str = "mountain_car"
    action_cost: float = 0.1  # reward = 100 * reached_goal - action_cost * a**2 (gymnasium: 0.1)
    max_episode_steps: int = 999  # gymnasium's time limit
    default_episodes: int = 250
    converge_window: int = 10  # converged: the goal reached in >= converge_min_successes ...
    converge_min_successes: int = 8  # ... of the last converge_window episodes (and from then on)


@dataclass
class SchemeConfig:
    name: str = "none"
    # Potential of terminal states. 0 is the convention the invariance results need; only the
    # soft-Q Prop. 2 experiment accepts another value, to show what breaks without it.
    terminal_potential: float = 0.0


@dataclass
class AcTabularConfig:
    name: str = "ac_tabular"
    lr_actor: float = 0.2
    lr_critic: float = 0.001
    gamma: float = 1.0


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


TASKS = ("train", "soft_q_equivalence", "exact")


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


ENV_SCHEMAS = {"puddle_jump": PuddleJumpConfig, "mountain_car": MountainCarConfig}
ALGO_SCHEMAS = {"ac_tabular": AcTabularConfig, "soft_q": SoftQConfig, "ac_nn": AcNNConfig}
# Which envs each algo can train, and which schemes it implements (PBA with soft-Q is not in the paper).
ALGO_ENVS = {"ac_tabular": ("puddle_jump",), "soft_q": ("puddle_jump",), "ac_nn": ("mountain_car",)}
ALGO_SCHEMES = {"ac_tabular": ("none", "pbrs", "ahead", "back"), "soft_q": ("none", "pbrs"),
                "ac_nn": ("none", "pbrs", "ahead", "back")}


def register_configs() -> None:
    """Store the schemas in Hydra's ConfigStore under ``<group>/<name>_schema``."""
    from hydra.core.config_store import ConfigStore

    cs = ConfigStore.instance()
    cs.store(name="pba_config_schema", node=Config)
    for name, node in ENV_SCHEMAS.items():
        cs.store(group="env", name=f"{name}_schema", node=node)
    for name, node in ALGO_SCHEMAS.items():
        cs.store(group="algo", name=f"{name}_schema", node=node)
    cs.store(group="scheme", name="scheme_schema", node=SchemeConfig)


def _require(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={value} is not allowed: {allowed}")


def validate(cfg: DictConfig) -> None:
    """Raise ``ConfigError`` for the first out-of-range or incompatible value of a composed config."""
    algo, env, scheme = cfg.algo.name, cfg.env.name, cfg.scheme.name
    _require(cfg.task in TASKS, "task", cfg.task, f"one of {list(TASKS)}")
    _require(env in ALGO_ENVS.get(algo, ()), "algo", algo,
             f"env={env} is trained by algo in {[a for a, e in ALGO_ENVS.items() if env in e]}")
    _require(scheme in ALGO_SCHEMES[algo], "scheme", scheme, f"algo={algo} supports {list(ALGO_SCHEMES[algo])}")
    _require(cfg.episodes >= 1, "episodes", cfg.episodes, "an integer >= 1")
    _require(cfg.batch_size >= 1, "batch_size", cfg.batch_size, "an integer >= 1")
    _require(0.0 < cfg.algo.gamma <= 1.0, "algo.gamma", cfg.algo.gamma, "0 < gamma <= 1")
    for key in ("lr_actor", "lr_critic", "lr"):
        if key in cfg.algo:
            _require(cfg.algo[key] > 0, f"algo.{key}", cfg.algo[key], "a learning rate > 0")
    if algo == "soft_q":
        _require(cfg.algo.gamma < 1.0, "algo.gamma", cfg.algo.gamma,
                 "< 1 for soft_q (with gamma = 1 the entropy bonus alpha*ln 5 per step outweighs the "
                 "-0.05 step cost and soft values grow without bound)")
        _require(cfg.algo.alpha > 0, "algo.alpha", cfg.algo.alpha, "a temperature > 0")
        _require(cfg.algo.lr <= 1.0, "algo.lr", cfg.algo.lr, "a learning rate in (0, 1]")
        _require(cfg.algo.q_init in ("zero", "potential"), "algo.q_init", cfg.algo.q_init, "zero or potential")
    if algo == "ac_nn":
        _require(all(h >= 1 for h in cfg.algo.hidden) and len(cfg.algo.hidden) >= 1, "algo.hidden",
                 list(cfg.algo.hidden), "a list of layer sizes, each >= 1")
        _require(cfg.algo.dtype in ("float32", "float64"), "algo.dtype", cfg.algo.dtype, "float32 or float64")
    if env == "mountain_car":
        e = cfg.env
        _require(e.action_cost >= 0, "env.action_cost", e.action_cost, "a cost >= 0")
        _require(e.max_episode_steps >= 1, "env.max_episode_steps", e.max_episode_steps, "an integer >= 1")
        _require(e.converge_window >= 1, "env.converge_window", e.converge_window, "an integer >= 1")
        _require(1 <= e.converge_min_successes <= e.converge_window, "env.converge_min_successes",
                 e.converge_min_successes, f"an integer in [1, env.converge_window={e.converge_window}]")
    _require(cfg.task != "exact" or env == "puddle_jump", "env", env, "puddle_jump for experiment=exact")
    _require(cfg.scheme.terminal_potential == 0.0 or cfg.task == "soft_q_equivalence",
             "scheme.terminal_potential", cfg.scheme.terminal_potential,
             "0 (a non-zero terminal potential is only for experiment=soft_q_equivalence)")
    if env == "puddle_jump":
        e = cfg.env
        _require(0.0 <= e.p_jump <= 1.0, "env.p_jump", e.p_jump, "a probability in [0, 1]")
        _require(e.max_episode_steps >= 1, "env.max_episode_steps", e.max_episode_steps, "an integer >= 1")
        _require(e.u1 > e.u0, "env.u1", e.u1, f"a value > env.u0={e.u0}")
        _require(e.converge_window >= 1, "env.converge_window", e.converge_window, "an integer >= 1")
        _require(e.p_jump > 0 or cfg.task != "exact", "env.p_jump", e.p_jump,
                 "> 0 for experiment=exact (at p_jump = 0 the goal is unreachable and no policy has a value)")
        _require(0.0 < e.converge_fraction <= 1.0, "env.converge_fraction", e.converge_fraction,
                 "a fraction in (0, 1]")


def to_objects(cfg: DictConfig) -> tuple[Any, str, Any]:
    """The (env, scheme name, algo) dataclass instances a trainer takes, from a composed config."""
    env = ENV_SCHEMAS[cfg.env.name](**OmegaConf.to_container(cfg.env, resolve=True))
    algo = ALGO_SCHEMAS[cfg.algo.name](**OmegaConf.to_container(cfg.algo, resolve=True))
    if hasattr(algo, "hidden"):
        algo.hidden = tuple(algo.hidden)  # hashable and immutable inside a frozen Member
    return env, cfg.scheme.name, algo
