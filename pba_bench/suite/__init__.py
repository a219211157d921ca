"""The shaping benchmark suite's potentials: one module per task, each potential a plain function
with its rationale (issue 16, in progress). The tasks are ``conf/env/<task>.yaml`` presets of
``env=gym`` that name these functions as the env's built-in potentials."""
