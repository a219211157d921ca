"""Compose a task config in-process, as ``pba-bench <overrides>`` would (for the tests)."""

from hydra import compose as hydra_compose
from hydra import initialize_config_dir

import hydra_plugins.pba_bench_sweeper.pba_sweeper  # noqa: F401  (registers hydra/sweeper=pba)
from pba_bench import build, cli, schemes


def compose(overrides: list[str]):
    """The task config ``pba-bench <overrides>`` composes, without Hydra's own node."""
    build.register_configs()
    with initialize_config_dir(config_dir=cli.config_dir(), version_base="1.3"):
        return hydra_compose("config", overrides=overrides)


# What an algo needs on the command line to make a run on its own (its own required keys):
# algo=external names the user's learner, here the shipped example.
ALGO_NEEDS = {"external": ["algo.train=pba_bench.examples.reinforce:train"]}


def algo_overrides(name: str) -> list[str]:
    """``algo=<name>`` and the overrides that algo requires (``ALGO_NEEDS``)."""
    return [f"algo={name}", *ALGO_NEEDS.get(name, [])]


# What a scheme needs where the env has none built in: DPBA and PIES an advice reward (one that
# reads the action alone serves any env with Discrete actions).
SCHEME_NEEDS = {name: ["scheme.advice_reward=pba_bench.examples.advice_grids:grid_good"]
                for name in schemes.needing("advice")}


def scheme_overrides(name: str) -> list[str]:
    """``scheme=<name>`` and the overrides that scheme requires (``SCHEME_NEEDS``)."""
    return [f"scheme={name}", *SCHEME_NEEDS.get(name, [])]
