"""The shaping benchmark suite's potentials: one module per task, each potential a plain function
with its rationale (``scripts/suite.sh``, docs/suite.md). The tasks are ``conf/env/<task>.yaml`` presets of
``env=gym`` that name these functions as the env's built-in potentials."""
