"""What ``pba-bench -m`` does between Hydra and the launcher: expand the whole sweep, compose and
validate every job, skip the complete ones, pack compatible runs, then launch the rest.

A bad value anywhere in the sweep, or a stored run made with another config or numerics version,
stops it before the first job trains. A job that fails is reported in one line after every job
has run (the others' runs are kept); a cluster job killed without a result (time limit, memory,
scancel) stops the sweep with one line naming why. Skipping happens here, before launch, so a cluster launcher
never receives a finished run. The Hydra plugin (``hydra_plugins.pba_bench_sweeper``) is a thin
shell that calls ``run``.
"""

from __future__ import annotations

import itertools
import os
import re
import sys
from pathlib import Path
from typing import Any

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override
from hydra.errors import HydraException
from hydra.core.utils import JobStatus
from hydra.types import HydraContext
from omegaconf import DictConfig, OmegaConf, open_dict

from pba_bench import build, config, files, sweep
from pba_bench.errors import JobFailedError, PbaBenchError

SWEEP_SIZE_ENV = "PBA_SWEEP_SIZE"  # set for the jobs, so that each can print [k/N]


def expand(overrides: list[Override]) -> list[list[str]]:
    """The cartesian product of the overrides, one list of ``key=value`` strings per job, in
    Hydra's basic-sweeper order (the last key varies fastest; a repeated key: the last one wins)."""
    choices: dict[str, list[str]] = {}
    for override in overrides:
        key = override.get_key_element()
        if override.is_sweep_override():
            if not override.is_discrete_sweep():
                raise HydraException(f"{key}: the pba sweeper takes lists and ranges, not "
                                     f"{override.value_type.name if override.value_type else 'this sweep'}")
            choices[key] = [f"{key}={value}" for value in override.sweep_string_iterator()]
        else:
            choices[key] = [f"{key}={override.get_value_element_as_str()}"]
    return [list(job) for job in itertools.product(*choices.values())]


def run(hydra_context: HydraContext, sweep_config: DictConfig, launcher: Any, params: dict[str, str],
        max_batch_size: int | None, arguments: list[str]) -> list:
    """Run a multirun: validate every job, skip complete runs, pack, launch; the launchers' returns."""
    config.validate_sweep(sweep_config.hydra)
    parser = OverridesParser.create(config_loader=hydra_context.config_loader)
    all_jobs = expand(parser.parse_overrides([f"{k}={v}" for k, v in params.items()] + list(arguments)))
    pending = []  # (overrides, composed task config, run directory)
    for job in all_jobs:
        cfg = hydra_context.config_loader.load_sweep_config(sweep_config, list(job))
        run_dir = Path(cfg.hydra.sweep.dir) / str(cfg.hydra.sweep.subdir)
        with open_dict(cfg):
            del cfg["hydra"]
        build.check(cfg)
        reason = sweep.incomplete_reason(run_dir, cfg) if cfg.resume else sweep.NOT_STARTED
        if reason is not None:
            if reason != sweep.NOT_STARTED:
                print(f"pba-bench: repairing {run_dir.resolve()}: {reason}", flush=True)
            pending.append((list(job), cfg, run_dir.resolve()))
    skipped = len(all_jobs) - len(pending)
    if skipped:
        print(f"pba-bench: {skipped} of {len(all_jobs)} runs already complete, skipped; "
              f"launching {len(pending)}", flush=True)
    sweep_dir = Path(sweep_config.hydra.sweep.dir)
    sweep_dir.mkdir(parents=True, exist_ok=True)
    OmegaConf.save(sweep_config, sweep_dir / "multirun.yaml")
    jobs = pack(pending, sweep_dir.resolve() / ".batches")
    os.environ[SWEEP_SIZE_ENV] = str(len(jobs))
    batch = max_batch_size or max(1, len(jobs))
    returns, failures = [], []
    for start in range(0, len(jobs), batch):
        try:
            results = launcher.launch(jobs[start:start + batch], initial_job_idx=start)
        except Exception as exc:  # a cluster job came back without a result: killed, cancelled, lost
            raise JobFailedError(ended_without_result(exc)) from None
        for index, r in enumerate(results, start=start + 1):
            if r.status == JobStatus.FAILED:
                failures.append(f"pba-bench: job {index}/{len(jobs)} ({shown_overrides(r.overrides)}) failed: "
                                f"{failure_line(r._return_value)}")  # return_value would print, then raise
        returns.append(results)
    if failures:
        print("\n".join(failures), file=sys.stderr, flush=True)
        raise JobFailedError(f"{len(failures)} of {len(jobs)} jobs failed (above); the runs of the other jobs "
                             "are kept: fix the cause and rerun the same command to train what is missing")
    return returns


HIDDEN_OVERRIDES = ("batch_spec=", "hydra.sweep.subdir=")  # the sweeper's own, not the user's


def shown_overrides(overrides: list[str]) -> str:
    """A job's overrides as the user typed them (the packing ones left out)."""
    return " ".join(o for o in overrides if not o.startswith(HIDDEN_OVERRIDES))


# Why a cluster job was killed, from the error its launcher reports: submitit names the Slurm
# state and quotes the job's error stream, where slurmstepd says why it killed it (a memory kill
# by the accounting poller leaves the state FAILED, hence the text patterns); a time limit comes
# back from the job itself, which submitit warns before the limit and then gives up requeueing.
KILLED = ((r"state: OUT_OF_MEMORY|exceeded memory limit", "it ran out of memory (hydra.launcher.mem_gb)"),
          (r"state: TIMEOUT|DUE TO TIME LIMIT|timed-out too many times",
           "it reached its time limit (hydra.launcher.timeout_min)"),
          (r"state: CANCELLED|CANCELLED AT", "it was cancelled (scancel)"),
          (r"state: NODE_FAIL", "its node failed"),
          (r"state: PREEMPTED", "it was preempted"))


def _why_killed(text: str) -> str | None:
    why = next((reason for pattern, reason in KILLED if re.search(pattern, text, flags=re.I)), None)
    state = re.search(r"state: ([A-Z_]+)", text)
    return f"{why} (Slurm state {state.group(1)})" if why and state else why


def failure_line(exc: BaseException) -> str:
    """One line for the exception a job raised: ours as it is, a cluster's kill by its reason,
    anything else with its type."""
    if isinstance(exc, PbaBenchError):
        return str(exc)
    why = _why_killed(str(exc))
    if why:
        return why
    first = (str(exc).strip().splitlines() or [""])[0]
    return f"{type(exc).__name__}: {first} (run that job alone to see the traceback)"


def ended_without_result(exc: BaseException) -> str:
    """One line for a launcher's error about a job that never returned a result."""
    state = re.search(r"state: ([A-Z_]+)", str(exc))
    what = _why_killed(str(exc)) or (f"Slurm state {state.group(1)}" if state else failure_line(exc))
    return (f"a cluster job ended without a result: {what}; the runs of jobs that finished are kept: "
            "rerun the same command to train what is missing")


def pack(pending: list, spec_dir: Path) -> list[list[str]]:
    """The jobs to launch: each group of compatible training runs (``sweep.batch_key``), in chunks
    of at most ``batch_size``, becomes one job whose spec file lists its runs; a ``batch_size`` of
    1 or an experiment launches as an ordinary job."""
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
