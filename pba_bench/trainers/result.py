"""What a trainer returns for one run."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class RunResult:
    """Per-episode curve columns (in file order), env steps taken, final parameters and a status.

    ``status`` is ``"ok"`` or ``"diverged"`` (a non-finite loss or value stopped training).
    """

    curve: dict[str, np.ndarray]
    env_steps: int
    params: dict[str, np.ndarray] = field(default_factory=dict)
    status: str = "ok"
