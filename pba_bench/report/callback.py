"""Hydra callback: write the sweep's report into the sweep folder when a multirun ends."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from pba_bench.errors import NoRunsError
from pba_bench.report import report


class ReportCallback(Callback):
    """``on_multirun_end``: ``report([sweep_dir], sweep_dir)`` and one line with the paths written."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        try:
            out = report([sweep_dir], sweep_dir)
        except NoRunsError:
            print(f"pba-bench: no training runs in {sweep_dir}: no report", flush=True)
            return
        for problem in out["problems"]:
            print(f"pba-bench-report: note: {problem}", flush=True)
        shown = ", ".join(str(p) for p in out["outputs"] if p.suffix in (".md", ".png"))
        print(f"pba-bench: report of {out['runs']} runs: {shown}", flush=True)
