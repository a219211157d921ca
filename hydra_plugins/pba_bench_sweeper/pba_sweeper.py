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

from pba_bench import cli, config, files, sweep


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
        pending = []  # (overrides, composed task config, run directory)
        for job in all_jobs:
            cfg = self.hydra_context.config_loader.load_sweep_config(self.config, list(job))
            run_dir = Path(cfg.hydra.sweep.dir) / str(cfg.hydra.sweep.subdir)
            with open_dict(cfg):
                del cfg["hydra"]
            config.validate(cfg)
            if not (cfg.resume and sweep.is_complete(run_dir, cfg)):
                pending.append((list(job), cfg, run_dir.resolve()))
        skipped = len(all_jobs) - len(pending)
        if skipped:
            print(f"pba-bench: {skipped} of {len(all_jobs)} runs already complete, skipped; "
                  f"launching {len(pending)}", flush=True)
        sweep_dir = Path(self.config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        OmegaConf.save(self.config, sweep_dir / "multirun.yaml")
        jobs = self._pack(pending, sweep_dir.resolve() / ".batches")
        os.environ[cli.SWEEP_SIZE_ENV] = str(len(jobs))
        batch = self.max_batch_size or max(1, len(jobs))
        returns = []
        for start in range(0, len(jobs), batch):
            results = self.launcher.launch(jobs[start:start + batch], initial_job_idx=start)
            for r in results:
                _ = r.return_value  # re-raises a job's exception
            returns.append(results)
        return returns

    @staticmethod
    def _pack(pending: list, spec_dir: Path) -> list[list[str]]:
        """The jobs to launch: each group of compatible training runs (``sweep.batch_key``), in
        chunks of at most ``batch_size``, becomes one job whose spec file lists its runs; a
        ``batch_size`` of 1 or an experiment launches as an ordinary job."""
        groups: dict = {}
        for index, (job, cfg, run_dir) in enumerate(pending, start=1):
            key = sweep.batch_key(cfg) if cfg.batch_size > 1 else None
            groups.setdefault(key if key is not None else f"solo:{index}", []).append((index, job, cfg, run_dir))
        if spec_dir.is_dir():
            for old in spec_dir.glob("*.yaml"):
                old.unlink()
        jobs = []
        for key, members in groups.items():
            if key.startswith("solo:"):
                jobs.append(members[0][1])
                continue
            # Interleave, so that every chunk gets a mix of schemes and the parallel jobs take about
            # equally long (look-ahead agents cost one more forward pass per step); a run's results
            # do not depend on its batch-mates.
            n_chunks = -(-len(members) // members[0][2].batch_size)
            for c in range(n_chunks):
                chunk = members[c::n_chunks]
                spec_dir.mkdir(parents=True, exist_ok=True)
                name = f"{len(jobs):04d}"
                spec = {"total": len(pending), "members": [
                    {"index": i, "run_dir": str(d), "overrides": j, "config": OmegaConf.to_container(c, resolve=True)}
                    for i, j, c, d in chunk]}
                files.write_atomic(spec_dir / f"{name}.yaml", OmegaConf.to_yaml(OmegaConf.create(spec)))
                jobs.append([*chunk[0][1], f"batch_spec={spec_dir / name}.yaml", f"hydra.sweep.subdir=.batches/{name}"])
        return jobs
