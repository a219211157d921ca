"""The ``pba`` sweeper plugin: a thin shell over ``pba_bench.sweeper``.

Hydra imports every module in the ``hydra_plugins`` namespace at the start-up of *any* Hydra
app, so this one must stay light and safe to execute outside ``sys.modules``: it imports only
Hydra, OmegaConf and the standard library, and it deliberately avoids
``from __future__ import annotations`` (a module-level dataclass with string annotations looks
itself up in ``sys.modules``, where Hydra's scan has not yet put it). The sweep itself, with
pba-bench's heavy imports, loads only when a pba-bench sweep starts.
"""

from dataclasses import dataclass
from typing import Any, Dict, List, Optional

from hydra.core.config_store import ConfigStore
from hydra.core.plugins import Plugins
from hydra.plugins.sweeper import Sweeper
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig


@dataclass
class PbaSweeperConf:
    _target_: str = "hydra_plugins.pba_bench_sweeper.pba_sweeper.PbaSweeper"
    max_batch_size: Optional[int] = None
    params: Optional[Dict[str, str]] = None


ConfigStore.instance().store(group="hydra/sweeper", name="pba", node=PbaSweeperConf, provider="pba_bench")


class PbaSweeper(Sweeper):
    """Hydra's cartesian product of the overrides, validated whole before any job is launched;
    complete runs skipped, compatible runs packed (``pba_bench.sweeper.run``)."""

    def __init__(self, max_batch_size: Optional[int] = None, params: Optional[Dict[str, str]] = None) -> None:
        self.max_batch_size = max_batch_size
        self.params = params or {}
        self.hydra_context: Optional[HydraContext] = None
        self.config: Optional[DictConfig] = None
        self.launcher: Any = None

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        self.hydra_context = hydra_context
        self.config = config
        self.launcher = Plugins.instance().instantiate_launcher(
            hydra_context=hydra_context, task_function=task_function, config=config)

    def sweep(self, arguments: List[str]) -> Any:
        # Imported here, not at the top: this module is executed by every Hydra app's plugin scan.
        from pba_bench import sweeper

        assert self.config is not None and self.hydra_context is not None
        return sweeper.run(self.hydra_context, self.config, self.launcher, self.params, self.max_batch_size,
                           arguments)
