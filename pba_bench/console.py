"""What every console command (``pba-bench``, ``-report``, ``-rerun``, ``-eval``) does the same way:
failures as one line and a non-zero exit, SIGTERM as a clean exit, the working folder's modules.

``commands(prog)`` wraps a command's body: a ``PbaBenchError`` prints its message, an ``OSError``
(a read-only folder, a full disk) the operation's path and reason, Ctrl-C and SIGTERM "interrupted";
each on one line, exit 2 (130 for Ctrl-C, 143 for SIGTERM). SIGTERM is turned into ``SystemExit``
so that every ``finally`` and temporary folder is cleaned up on the way out. A core module: the
runner asks it whether a ``SystemExit`` is the signal's or a learner's own.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from collections.abc import Iterator

from pba_bench.errors import PbaBenchError

INTERRUPTED_EXIT, TERMINATED_EXIT = 130, 143


_terminated = False  # this process received SIGTERM (its SystemExit is the signal's, not a learner's)


def terminated() -> bool:
    """Whether this process received SIGTERM (and is unwinding for it)."""
    return _terminated


def _on_sigterm(signum, frame) -> None:
    global _terminated
    _terminated = True
    raise SystemExit(TERMINATED_EXIT)  # unwinds like Ctrl-C: every finally runs


def exit_cleanly_on_sigterm() -> None:
    """Make SIGTERM unwind the main thread (``finally`` blocks run, temporary folders go)."""
    with contextlib.suppress(ValueError):  # not the main thread: leave the default
        signal.signal(signal.SIGTERM, _on_sigterm)


def os_error_line(exc: OSError) -> str:
    """One line for a failed file operation: what failed, where."""
    where = f": {exc.filename}" if exc.filename else ""
    return f"{exc.strerror or type(exc).__name__}{where}"


@contextlib.contextmanager
def commands(prog: str) -> Iterator[None]:
    """Run a command's body with one-line failures (see the module docstring)."""
    exit_cleanly_on_sigterm()
    try:
        yield
    except PbaBenchError as exc:
        _fail(prog, str(exc), 2)
    except KeyboardInterrupt:
        _fail(prog, "interrupted (Ctrl-C); what finished is kept, rerun the same command to go on", INTERRUPTED_EXIT)
    except SystemExit:
        if not _terminated:
            raise
        _fail(prog, "terminated (SIGTERM); what finished is kept, rerun the same command to go on", TERMINATED_EXIT)
    except OSError as exc:
        _fail(prog, os_error_line(exc), 2)


def _fail(prog: str, message: str, status: int) -> None:
    print(f"{prog}: error: {message}", file=sys.stderr, flush=True)
    sys.exit(status)


def use_working_folder_modules() -> None:
    """Let ``env.id=my_module:MyEnv-v0`` and ``scheme.potential=my_module:phi`` import from the folder
    a command runs in, as ``python -m`` would (a console script's path lacks it), in workers too."""
    cwd = os.getcwd()
    if cwd not in sys.path:
        sys.path.insert(0, cwd)
    paths = os.environ.get("PYTHONPATH", "").split(os.pathsep)
    if cwd not in paths:
        os.environ["PYTHONPATH"] = os.pathsep.join([cwd, *[p for p in paths if p]])
