"""The ``pba`` sweeper: expand the whole sweep, compose and validate every job, skip the complete
ones, then launch the rest.

Hydra discovers it because it lives in the ``hydra_plugins`` namespace package (``pba_bench.cli``
also registers it explicitly); ``conf/config.yaml`` selects it for ``-m``. A bad value anywhere
in the sweep, or a stored run made with another config, stops it before the first job trains.
Skipping happens here, before launch, so a cluster launcher never receives a finished run.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.plugins import Plugins
from hydra.plugins.sweeper import Sweeper
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, OmegaConf, open_dict

from pba_bench import cli, config, sweep


@dataclass
class PbaSweeperConf:
    _target_: str = "hydra_plugins.pba_bench_sweeper.pba_sweeper.PbaSweeper"
    max_batch_size: int | None = None
    params: dict[str, str] | None = None


ConfigStore.instance().store(group="hydra/sweeper", name="pba", node=PbaSweeperConf, provider="pba_bench")


class PbaSweeper(Sweeper):
    """BasicSweeper's cartesian product, validated whole before any job is launched.

    (Not a BasicSweeper subclass: Hydra's plugin scan re-imports that module, which breaks its
    ``super()`` calls for subclasses defined against the first import.)
    """

    def __init__(self, max_batch_size: int | None = None, params: dict[str, str] | None = None) -> None:
        self.max_batch_size = max_batch_size
        self.params = params or {}
        self.hydra_context: HydraContext | None = None
        self.config: DictConfig | None = None
        self.launcher = None

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        self.hydra_context = hydra_context
        self.config = config
        self.launcher = Plugins.instance().instantiate_launcher(
            hydra_context=hydra_context, task_function=task_function, config=config)

    def sweep(self, arguments: list[str]) -> Any:
        assert self.config is not None and self.launcher is not None and self.hydra_context is not None
        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        params = [f"{k}={v}" for k, v in self.params.items()]
        overrides = parser.parse_overrides(params + list(arguments))
        all_jobs = BasicSweeper.split_arguments(overrides, None)[0]
        jobs = []
        for job in all_jobs:
            cfg = self.hydra_context.config_loader.load_sweep_config(self.config, list(job))
            run_dir = Path(cfg.hydra.sweep.dir) / str(cfg.hydra.sweep.subdir)
            with open_dict(cfg):
                del cfg["hydra"]
            config.validate(cfg)
            if not (cfg.resume and sweep.is_complete(run_dir, cfg)):
                jobs.append(job)
        skipped = len(all_jobs) - len(jobs)
        if skipped:
            print(f"pba-bench: {skipped} of {len(all_jobs)} runs already complete, skipped; "
                  f"launching {len(jobs)}", flush=True)
        os.environ[cli.SWEEP_SIZE_ENV] = str(len(jobs))
        sweep_dir = Path(self.config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        OmegaConf.save(self.config, sweep_dir / "multirun.yaml")
        batch = self.max_batch_size or max(1, len(jobs))
        returns = []
        for start in range(0, len(jobs), batch):
            results = self.launcher.launch(jobs[start:start + batch], initial_job_idx=start)
            for r in results:
                _ = r.return_value  # re-raises a job's exception
            returns.append(results)
        return returns
