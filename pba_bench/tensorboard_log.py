"""``logger=tensorboard``: a run's per-episode columns as TensorBoard scalars, in ``<run>/tensorboard/``.

One TensorBoard run per pba-bench run, inside its run directory, so ``tensorboard --logdir
outputs/sweeps/NAME`` lists a sweep's runs by their folders (named by their overrides) and
overlays schemes, seeds and learning rates. Tags: ``curve/<column>`` and ``diagnostics/<column>``
at step = episode (1-based), ``eval/<column>`` at each evaluation point's episode; the run's
overrides as the text ``overrides``. Written when a run finishes (a packed batch: when the batch
finishes), so a sweep's board fills run by run while it trains. Off by default; nothing here is
imported then (``runner`` calls ``write`` only under ``logger=tensorboard``).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from pba_bench import files
from pba_bench.trainers.run import Run

FOLDER = "tensorboard"


def remove(run_dir: Path) -> None:
    """Delete a run's old event files (before it is retrained in place)."""
    if (Path(run_dir) / FOLDER).is_dir():
        shutil.rmtree(Path(run_dir) / FOLDER)


def overrides(run_dir: Path, run: Run) -> list[str]:
    """The run's command-line overrides (Hydra's ``.hydra/overrides.yaml``), else its env, algo, scheme and seed."""
    path = Path(run_dir) / ".hydra" / "overrides.yaml"
    if path.is_file():
        return [str(o) for o in files.yaml_data(path.read_text()) or []]
    return [f"env={run.env.name}", f"algo={run.algo.name}", f"scheme={run.scheme.name}", f"seed={run.seed}"]


def write(run_dir: Path, run: Run, result) -> Path:
    """Write every curve and diagnostics column of ``result`` (and its evaluation points) as scalars; the folder."""
    from torch.utils.tensorboard import SummaryWriter

    folder = Path(run_dir) / FOLDER
    remove(run_dir)
    writer = SummaryWriter(log_dir=str(folder))
    try:
        writer.add_text("overrides", " ".join(overrides(run_dir, run)), 0)
        for group, table in (("curve", result.curve), ("diagnostics", result.diagnostics or {})):
            for column, values in table.items():
                for episode, value in enumerate(np.asarray(values, np.float64), start=1):
                    writer.add_scalar(f"{group}/{column}", value, episode)
        evaluation = result.evaluation or {}
        for column, values in evaluation.items():
            if column not in ("episode",):
                for episode, value in zip(evaluation["episode"], np.asarray(values, np.float64)):
                    writer.add_scalar(f"eval/{column}", value, int(episode))
    finally:
        writer.close()
    return folder
