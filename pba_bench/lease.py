"""One sweep at a time per sweep folder: a lease file, and the ticket its jobs carry.

A sweep takes ``<sweep folder>/.lease.json`` before it changes anything there and holds it until it
ends: the file names its owner (host, pid, the pid's start time, a random token) and a heartbeat
the owner rewrites every ``HEARTBEAT_S`` seconds from a thread. A second sweep into the folder
finds a live lease and stops with one line naming the owner. A lease is stale, and may be taken
over: on the owner's host when the owner process is gone (its pid and start time), elsewhere when
its heartbeat is older than its ``stale_after_s``. The file is created with ``O_EXCL`` and taken over by rename then re-read, which
holds on shared file systems (NFS, Lustre) where ``flock`` does not.

Each job gets a ``Ticket`` (the lease's path and token). ``Ticket.check`` raises ``LeaseLostError``
unless the lease is still its owner's and alive; the runner calls it before it writes a run, so a
job whose owner died or was interrupted writes nothing. ``Ticket.watch`` runs in a job process
other than the owner: on the owner's host it ends the process (``LOST_EXIT``) within a second of
the owner's death, whatever killed it, or of the lease's release; on another host (a Slurm job,
which outlives its submitter by design) when the lease goes stale or is released.
"""

from __future__ import annotations

import json
import os
import secrets
import socket
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from pba_bench import reaper
from pba_bench.errors import LeaseLostError, SweepBusyError

LEASE = ".lease.json"
HEARTBEAT_S = 5.0
STALE_AFTER_S = 60.0  # a heartbeat this old means the owner is gone (or hung): its lease may be taken
LOST_EXIT = 75  # a job process's exit status when its sweep's lease is lost (EX_TEMPFAIL)


@dataclass(frozen=True)
class Ticket:
    """What a job needs to know its sweep still owns the folder: the lease file and its token,
    and whether the job runs beside the owner (a local launcher) or on a cluster node."""

    path: str
    token: str
    local: bool = True

    def read(self) -> dict | None:
        """The lease file's content, or None if it is gone or unreadable."""
        try:
            data = json.loads(Path(self.path).read_text())
        except (OSError, ValueError):
            return None
        return data if isinstance(data, dict) else None

    def lost_reason(self) -> str | None:
        """Why this ticket's lease no longer stands (None while it does)."""
        data = self.read()
        if data is None:
            return "the sweep that launched this job has ended or was interrupted (its lease is gone)"
        if data.get("token") != self.token:
            return f"another sweep (pid {data.get('pid')} on {data.get('host')}) has taken over the sweep folder"
        if data.get("host") == socket.gethostname():  # the owner's own process says it all (a busy
            if reaper.alive(int(data["pid"]), data.get("started")):  # owner may beat late: not stale)
                return None
            return f"the sweep that launched this job (pid {data['pid']}) has died"
        if time.time() - float(data.get("heartbeat", 0)) > float(data.get("stale_after_s", STALE_AFTER_S)):
            return "the sweep that launched this job stopped beating its lease (dead or hung)"
        return None

    def check(self) -> None:
        """``LeaseLostError`` unless the lease is still this ticket's owner's and alive: called before
        a job writes, so that nothing is written for a sweep that is gone."""
        reason = self.lost_reason()
        if reason is not None:
            raise LeaseLostError(f"{reason}: this job writes nothing ({Path(self.path).parent})")

    def watch(self, poll_s: float = 0.5) -> None:
        """In a job process that is not the owner: a daemon thread that ends the process with
        ``LOST_EXIT`` once the lease is lost (polled every ``poll_s`` seconds on the owner's host, every
        ``HEARTBEAT_S`` elsewhere). Started once per process; the latest ticket is the one watched."""
        global _watched
        data = self.read()
        if data is None or int(data.get("pid", -1)) == os.getpid():
            return  # the owner runs its jobs itself (the basic launcher): nothing to watch
        with _watch_lock:
            first = _watched is None
            _watched = self
        if first:
            interval = poll_s if self.local else HEARTBEAT_S
            threading.Thread(target=_watch_loop, args=(interval,), name="pba-bench-lease-watch", daemon=True).start()


_watched: Ticket | None = None
_watch_lock = threading.Lock()


def _watch_loop(interval: float) -> None:
    while True:
        time.sleep(interval)
        ticket = _watched
        if ticket is not None and ticket.lost_reason() is not None:
            os._exit(LOST_EXIT)  # from a thread: ends the process even while it blocks in a write


class Lease:
    """The owner's side: ``acquire`` (or ``SweepBusyError``), a heartbeat thread, ``release``."""

    def __init__(self, folder: Path, stale_after_s: float = STALE_AFTER_S):
        self.path = Path(folder) / LEASE
        self.token = secrets.token_hex(8)
        self.stale_after_s = stale_after_s
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def _content(self) -> dict:
        pid = os.getpid()
        return {"token": self.token, "host": socket.gethostname(), "pid": pid, "started": reaper.start_time(pid),
                "since": getattr(self, "_since", time.time()), "heartbeat": time.time(),
                "stale_after_s": self.stale_after_s}

    def _write_new(self) -> bool:
        """Create the lease file if there is none; whether this call created it."""
        try:
            fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            return False
        with os.fdopen(fd, "w") as f:
            json.dump(self._content(), f)
        return True

    def _replace(self) -> None:
        tmp = self.path.with_name(f"{LEASE}.{self.token}.tmp")
        tmp.write_text(json.dumps(self._content()))
        os.replace(tmp, self.path)

    def acquire(self, local: bool = True) -> Ticket:
        """Take the folder's lease (creating the folder), start its heartbeat, and return the ticket
        for its jobs. ``SweepBusyError`` naming the owner if a live sweep holds it."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._since = time.time()
        ticket = Ticket(str(self.path.absolute()), self.token, local)
        if not self._write_new():
            holder = Ticket(str(self.path), "").read()
            stale = holder is None or Ticket(str(self.path), str(holder.get("token"))).lost_reason() is not None
            if not stale:
                age = time.time() - float(holder.get("heartbeat", 0))
                since = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(float(holder.get("since", 0))))
                raise SweepBusyError(
                    f"{self.path.parent} is in use by another sweep (pid {holder.get('pid')} on {holder.get('host')}, "
                    f"since {since}, heartbeat {age:.0f}s ago): wait for it to end, or choose another name=...")
            self._replace()  # a dead owner's lease: take it over, then make sure no one else did at once
            time.sleep(0.05)
            if ticket.read() is None or ticket.read().get("token") != self.token:
                raise SweepBusyError(f"{self.path.parent} was taken over by another sweep at the same moment; "
                                     "choose another name=... or try again")
        self._thread = threading.Thread(target=self._beat, name="pba-bench-lease", daemon=True)
        self._thread.start()
        return ticket

    def _beat(self) -> None:
        while not self._stop.wait(HEARTBEAT_S):
            current = Ticket(str(self.path), self.token).read()
            if current is None or current.get("token") != self.token:
                return  # taken over or removed: never write another's lease
            try:
                self._replace()
            except OSError:
                pass  # a full disk or a lost mount: the next beat tries again

    def release(self) -> None:
        """Stop the heartbeat and remove the lease if it is still ours (its jobs then write nothing)."""
        self._stop.set()
        current = Ticket(str(self.path), self.token).read()
        if current is not None and current.get("token") == self.token:
            self.path.unlink(missing_ok=True)
