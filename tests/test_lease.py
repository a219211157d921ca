"""A sweep folder's lease (``pba_bench.lease``): one live owner, a dead or hung one taken over, and
tickets that stop standing the moment their owner is gone."""

import json
import os
import subprocess
import sys
import time

import pytest

from pba_bench import lease
from pba_bench.errors import LeaseLostError, SweepBusyError


def test_a_second_owner_is_refused_naming_the_first_and_a_released_lease_is_free(tmp_path):
    first = lease.Lease(tmp_path)
    ticket = first.acquire()
    ticket.check()
    with pytest.raises(SweepBusyError, match=f"in use by another sweep \\(pid {os.getpid()} on .*heartbeat"):
        lease.Lease(tmp_path).acquire()
    first.release()
    assert not (tmp_path / lease.LEASE).exists()
    with pytest.raises(LeaseLostError, match="has ended or was interrupted"):
        ticket.check()
    second = lease.Lease(tmp_path)
    second.acquire().check()
    second.release()


def _dead_pid() -> int:
    proc = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    return int(proc.stdout)


def test_a_dead_owners_lease_is_taken_over_and_its_tickets_stop(tmp_path):
    owner = lease.Lease(tmp_path)
    old = owner.acquire()
    owner._stop.set()  # as if killed: its heartbeat thread is gone ...
    data = json.loads((tmp_path / lease.LEASE).read_text())
    (tmp_path / lease.LEASE).write_text(json.dumps({**data, "pid": _dead_pid()}))  # ... and so is its process
    assert "has died" in old.lost_reason()
    new = lease.Lease(tmp_path).acquire()
    new.check()
    with pytest.raises(LeaseLostError, match="another sweep .* has taken over"):
        old.check()


def test_a_lease_whose_heartbeat_stopped_is_stale_on_another_host(tmp_path):
    owner = lease.Lease(tmp_path, stale_after_s=0.2)
    ticket = owner.acquire(local=False)
    owner._stop.set()
    data = json.loads((tmp_path / lease.LEASE).read_text())
    (tmp_path / lease.LEASE).write_text(json.dumps({**data, "host": "elsewhere", "heartbeat": time.time() - 1}))
    assert "stopped beating its lease" in ticket.lost_reason()
    lease.Lease(tmp_path).acquire()  # taken over


def test_the_heartbeat_keeps_a_lease_fresh(tmp_path, monkeypatch):
    monkeypatch.setattr(lease, "HEARTBEAT_S", 0.05)
    owner = lease.Lease(tmp_path, stale_after_s=0.5)
    ticket = owner.acquire()
    first = json.loads((tmp_path / lease.LEASE).read_text())["heartbeat"]
    time.sleep(0.8)
    assert json.loads((tmp_path / lease.LEASE).read_text())["heartbeat"] > first
    ticket.check()  # older than stale_after_s since it was taken, but beaten since
    owner.release()


def test_a_watched_job_process_ends_when_its_owner_is_killed(tmp_path):
    # the owner: a process holding the lease; the job: a process watching it (as a loky worker does)
    owner = subprocess.Popen([sys.executable, "-c", "import sys, time; from pba_bench import lease; "
                              f"t = lease.Lease({str(tmp_path)!r}).acquire(); print('ready', flush=True); "
                              "time.sleep(600)"], stdout=subprocess.PIPE, text=True)
    assert owner.stdout.readline().strip() == "ready"
    token = json.loads((tmp_path / lease.LEASE).read_text())["token"]
    job = subprocess.Popen([sys.executable, "-c", "import time; from pba_bench import lease; "
                            f"lease.Ticket({str(tmp_path / lease.LEASE)!r}, {token!r}).watch(0.1); time.sleep(600)"])
    time.sleep(1.0)
    assert job.poll() is None  # its owner lives: it goes on
    owner.kill()  # kill -9: no cleanup at all
    owner.wait()
    assert job.wait(timeout=10) == lease.LOST_EXIT
