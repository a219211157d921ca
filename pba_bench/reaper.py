"""A sweep's local worker processes end with it, whatever kills it.

A parallel launcher's workers (loky's, submitit_local's) are the sweep's children; killed with
SIGKILL or by the OOM killer, the sweep leaves them running with parent 1 — busy, idle, or blocked
forever writing a result nobody reads. ``Reaper`` starts a small watcher process beside the sweep:
every ``POLL_S`` seconds it notes the sweep's descendants, and once the sweep process is gone it
kills each of them. When the sweep ends on its own it stops the watcher first (``stop``), which
then exits without killing anything. Linux only (it reads ``/proc``); elsewhere it does nothing.
The watcher runs this file as a script, standard library only, so it is up in milliseconds; the
lease (``pba_bench.lease``) uses its test of a process's identity.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

POLL_S = 0.2


def start_time(pid: int) -> str | None:
    """The process's start time in clock ticks since boot (``/proc/<pid>/stat`` field 22): with the
    pid it names one process, even after the pid is reused. None where there is no ``/proc``."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text.rpartition(")")[2].split()[19]


def alive(pid: int, started: str | None) -> bool:
    """Whether the process ``pid`` that started at ``started`` still runs (on this host)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # another user's process: it exists
    return started is None or start_time(pid) in (None, started)


def _parents() -> dict[int, int]:
    """pid -> parent pid of every process (``/proc/<pid>/stat``)."""
    out = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                out[int(entry.name)] = int((entry / "stat").read_text().rpartition(")")[2].split()[1])
            except (OSError, ValueError, IndexError):
                pass
    return out


def descendants(pid: int) -> set[int]:
    """Every process below ``pid`` (children, their children, ...)."""
    children: dict[int, list[int]] = {}
    for child, parent in _parents().items():
        children.setdefault(parent, []).append(child)
    found, todo = set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in found:
                found.add(child)
                todo.append(child)
    return found


def watch(owner: int, started: str | None) -> None:
    """The watcher's loop (its process's ``main``): note ``owner``'s descendants until ``owner`` dies,
    then kill them; return at once if stdin closes while ``owner`` lives (the sweep stopped it)."""
    stopped = threading.Event()

    def read_stdin() -> None:
        sys.stdin.read()  # returns at EOF: the owner closed it, or died
        stopped.set()

    threading.Thread(target=read_stdin, daemon=True).start()
    known: set[int] = set()
    me = os.getpid()
    while True:
        if not alive(owner, started):
            for pid in known:
                try:
                    os.kill(pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
            return
        if stopped.is_set():
            return
        known = (known | descendants(owner)) - {me}
        time.sleep(POLL_S)


class Reaper:
    """The watcher process of this sweep (``start`` ... ``stop``)."""

    def __init__(self) -> None:
        self.process: subprocess.Popen | None = None

    def start(self) -> None:
        if not Path("/proc/self/stat").is_file():
            return
        owner = os.getpid()
        # its own session: a Ctrl-C or a group kill of the sweep does not stop it before it reaps
        self.process = subprocess.Popen([sys.executable, "-S", __file__, str(owner), str(start_time(owner))],
                                        stdin=subprocess.PIPE, start_new_session=True)

    def stop(self) -> None:
        """End the watcher without killing anything (the sweep ended on its own)."""
        if self.process is not None:
            self.process.stdin.close()
            self.process.wait(timeout=30)
            self.process = None


if __name__ == "__main__":
    watch(int(sys.argv[1]), None if sys.argv[2] == "None" else sys.argv[2])
