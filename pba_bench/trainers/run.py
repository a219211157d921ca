"""A ``Run``: one job's config as the typed, frozen object every trainer takes.

``pba_bench.build.make_run`` builds it once, at the boundary (a single run, each job of a sweep,
each member of a packed job), after one validation pass in a fixed order: schema (Hydra), env
(its spec's ``validate`` and the spaces), algo (``trainers.registry.validate``), cross rules (the
potential probed where training first calls it). A trainer reads everything from it: the env
config and its bound ``EnvSpec``, the scheme with its potential resolved, the algo config and its
bound ``AlgoSpec``, the seed, the episode budget, the evaluation plan and the task. It never looks
an env or algo up by name and never raises a config error.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from pba_bench import potentials
from pba_bench.envs import registry as env_registry
from pba_bench.envs.spec import EnvSpec
from pba_bench.trainers import registry
from pba_bench.trainers.evaluation import Plan
from pba_bench.trainers.registry import AlgoSpec


@dataclass(frozen=True)
class Run:
    """One run, bound to its env's and its algo's specs: typed parts only (the schemas' instances,
    the resolved scheme, the plans). What a run record stores is the resolved config it was built
    from, which its caller keeps (``pba_bench.runner``); a ``Run`` never carries it. ``save_policy``
    and ``logger``: what the run leaves beside its record (no part of its results)."""

    env: Any
    env_spec: EnvSpec
    scheme: potentials.Scheme
    algo: Any
    algo_spec: AlgoSpec
    seed: int
    episodes: int
    evaluation: Plan = field(default_factory=Plan)
    task: str = "train"
    max_env_steps: int | None = None  # a step budget (env steps summed over the envs) instead of `episodes`
    save_policy: bool = True  # the final policy (and snapshots: evaluation.save_every) beside the record
    logger: str = "none"  # none | tensorboard


def of(env, scheme: potentials.Scheme | str, algo, seed: int, episodes: int, evaluation: Plan | None = None) -> Run:
    """A ``Run`` from objects, for code that trains without a composed config (tests, benchmarks):
    the specs are bound here, once, by name; a bare scheme name takes the env's built-in potential."""
    return Run(env=env, env_spec=env_registry.spec(env.name), scheme=potentials.as_scheme(scheme, env), algo=algo,
               algo_spec=registry.spec(algo.name), seed=int(seed), episodes=int(episodes),
               evaluation=evaluation or Plan())
