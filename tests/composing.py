"""Compose a task config in-process, as ``pba-bench <overrides>`` would (for the tests)."""

from hydra import compose as hydra_compose
from hydra import initialize_config_dir

import hydra_plugins.pba_bench_sweeper.pba_sweeper  # noqa: F401  (registers hydra/sweeper=pba)
from pba_bench import build, cli


def compose(overrides: list[str]):
    """The task config ``pba-bench <overrides>`` composes, without Hydra's own node."""
    build.register_configs()
    with initialize_config_dir(config_dir=cli.config_dir(), version_base="1.3"):
        return hydra_compose("config", overrides=overrides)
