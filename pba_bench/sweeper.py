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

import copy
import dataclasses
import itertools
import math
import os
import re
import shutil
import sys
from pathlib import Path
from typing import Any

from hydra._internal.config_loader_impl import get_overrides_dirname
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override
from hydra.errors import HydraException
from hydra.core.utils import JobStatus
from hydra.types import HydraContext
from omegaconf import DictConfig, OmegaConf, open_dict

from pba_bench import build, config, files, lease, packed, reaper, sweep
from pba_bench.errors import ConfigError, JobFailedError, NoRunsError, PbaBenchError, ReportError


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
    size = math.prod(len(values) for values in choices.values())
    if size > MAX_JOBS:
        raise ConfigError(f"this sweep has {size:,} jobs ({' x '.join(str(len(v)) for v in choices.values())}); "
                          f"at most {MAX_JOBS:,} are allowed: sweep fewer values")
    return [list(job) for job in itertools.product(*choices.values())]


class Composer:
    """The resolved task config and run directory of each job of a sweep, as Hydra composes them.

    Hydra composes (tens of milliseconds) one job per distinct choice of config groups, and per
    override that is not a plain ``key=value`` of a scalar; the jobs that differ from it only in
    such values are derived from its config by applying them as Hydra does
    (``OmegaConf.update(cfg, key, value, merge=True)`` on the struct config, which checks each
    value's type), resolving, and putting the old values back, in the folder Hydra would name
    (``hydra.job.override_dirname``). A value Hydra would reject sends the job through Hydra
    itself, for Hydra's message. ``tests/test_sweep.py`` checks that every run a sweep stores has
    the config a solo ``pba-bench`` run composes.
    """

    STANDARD_SUBDIR = "${hydra.job.override_dirname}"
    _UNSET = object()

    def __init__(self, hydra_context: HydraContext, sweep_config: DictConfig):
        self.loader = hydra_context.config_loader
        self.sweep_config = sweep_config
        self.parser = OverridesParser.create(config_loader=self.loader)
        self.groups = set(self.loader.list_groups(""))
        naming = sweep_config.hydra.job.config.override_dirname
        self.naming = (list(naming.exclude_keys), naming.item_sep, naming.kv_sep)
        self.templates: dict[tuple, DictConfig] = {}
        self.resolved: dict[tuple, dict] = {}
        self.interpolations: dict[tuple, list[str] | None] = {}  # None: every key may be read

    def _is_value(self, override: Override) -> bool:
        key = override.key_or_group
        return (override.package is None and not (override.is_delete() or override.is_add() or override.is_force_add())
                and key not in self.groups and "/" not in key and not override.is_hydra_override()
                and not isinstance(override.value(), (dict, list)))

    def _hydra(self, job: list[str]) -> tuple[DictConfig, Path, bool]:
        cfg = self.loader.load_sweep_config(self.sweep_config, list(job))
        run_dir = Path(cfg.hydra.sweep.dir) / str(cfg.hydra.sweep.subdir)
        standard = OmegaConf.to_container(cfg.hydra.sweep, resolve=False)["subdir"] == self.STANDARD_SUBDIR
        with open_dict(cfg):
            del cfg["hydra"]
        return cfg, run_dir, standard

    def _derive(self, signature: tuple, values: list[Override]) -> config.Plain | None:
        """The template with ``values`` applied, resolved; None if Hydra's rule rejects one. The
        template is updated in place (which checks and converts each value) and put back; when no
        interpolation can read a changed key, the converted values go into a copy of the template's
        resolved form, since resolving the whole config again is most of a derived job's cost."""
        template = self.templates[signature]
        old, new = [], []
        try:
            for override in values:
                key = override.key_or_group
                old.append((key, OmegaConf.select(template, key, default=self._UNSET)))
                OmegaConf.update(template, key, override.value(), merge=True)
                new.append((key, OmegaConf.select(template, key)))
            interpolations = self.interpolations[signature]
            if interpolations is None or any(key in text for key, _ in new for text in interpolations) or \
                    any(isinstance(value, str) and "${" in value for _, value in new):
                return config.plain(template)
            cfg = copy.deepcopy(self.resolved[signature])
            for key, value in new:
                *parents, leaf = key.split(".")
                node = cfg
                for part in parents:
                    node = node[part]
                node[leaf] = value
            return config.plain(cfg)
        except Exception:  # let Hydra raise its own message for this job
            return None
        finally:
            for key, value in reversed(old):
                if value is not self._UNSET:
                    OmegaConf.update(template, key, value, merge=True)

    def _keep(self, signature: tuple, cfg: DictConfig) -> None:
        """Keep a Hydra-composed config as the template of its signature, with its resolved form
        and its interpolations (a relative one or a resolver call counts as reading every key)."""
        self.templates[signature] = cfg
        self.resolved[signature] = OmegaConf.to_container(cfg, resolve=True)
        texts = [t for t in config.strings(OmegaConf.to_container(cfg, resolve=False)) if "${" in t]
        self.interpolations[signature] = None if any("${." in t or ":" in t for t in texts) else texts


    def compose(self, job: list[str]) -> tuple[config.Plain, Path]:
        """(resolved task config without Hydra's node, run directory) of one job's overrides."""
        overrides = self.parser.parse_overrides(list(job))
        values = [o for o in overrides if self._is_value(o)]
        signature = tuple(o.input_line for o in overrides if not self._is_value(o))
        if signature in self.templates:
            cfg = self._derive(signature, values)
            if cfg is not None:
                exclude, item_sep, kv_sep = self.naming
                subdir = get_overrides_dirname([o for o in overrides if not o.is_hydra_override()], exclude,
                                               item_sep, kv_sep)
                return cfg, Path(self.sweep_config.hydra.sweep.dir) / subdir
        cfg, run_dir, standard = self._hydra(job)
        if standard:
            self._keep(signature, cfg)
        return config.plain(cfg), run_dir


MAX_JOBS = 100_000  # a sweep larger than this is a typo (seed=0-1000000), refused before it is expanded


def _unique(jobs: list[list[str]]) -> list[list[str]]:
    """The jobs in order, each once (``seed=0-3,2`` names seed 2 twice: it trains once)."""
    seen: set[tuple[str, ...]] = set()
    return [job for job in jobs if not (tuple(job) in seen or seen.add(tuple(job)))]


def is_cluster(launcher_cfg: DictConfig) -> bool:
    """Whether the launcher runs jobs on other machines (Slurm), not as processes beside this one."""
    return "slurm" in str(launcher_cfg.get("_target_", "")).lower()


def spawns_workers(launcher_cfg: DictConfig) -> bool:
    """Whether the launcher runs jobs in worker processes on this machine (joblib's, submitit_local's)."""
    target = str(launcher_cfg.get("_target_", ""))
    return not is_cluster(launcher_cfg) and "BasicLauncher" not in target


def run(hydra_context: HydraContext, sweep_config: DictConfig, launcher: Any, params: dict[str, str],
        max_batch_size: int | None, arguments: list[str]) -> list:
    """Run a multirun: validate every job, take the sweep folder's lease, skip complete runs, pack,
    launch, then write the report; the launchers' returns."""
    config.validate_sweep(sweep_config.hydra)
    parser = OverridesParser.create(config_loader=hydra_context.config_loader)
    all_jobs = _unique(expand(parser.parse_overrides([f"{k}={v}" for k, v in params.items()] + list(arguments))))
    if len(all_jobs) > 1000:
        print(f"pba-bench: composing and validating {len(all_jobs)} jobs", flush=True)
    composer = Composer(hydra_context, sweep_config)
    composed = []
    for job in all_jobs:
        cfg, run_dir = composer.compose(job)
        cfg = build.with_presets(cfg, job)
        if cfg.batch_spec:
            sweep_only = "it is set by the sweeper on each job of a sweep (the name of the file listing its runs)"
            raise ConfigError(f"batch_spec={cfg.batch_spec} is not allowed: {sweep_only}; leave it unset")
        build.check(cfg)
        composed.append((job, cfg, run_dir))
    sweep_dir = Path(sweep_config.hydra.sweep.dir)
    owner = lease.Lease(sweep_dir)
    ticket = owner.acquire(local=not is_cluster(sweep_config.hydra.launcher))
    workers = reaper.Reaper()
    if spawns_workers(sweep_config.hydra.launcher):
        workers.start()
    try:
        returns = _launch(composed, sweep_config, sweep_dir, launcher, max_batch_size, ticket)
    finally:
        owner.release()
        workers.stop()
    write_report(sweep_dir)
    return returns


def _launch(composed: list, sweep_config: DictConfig, sweep_dir: Path, launcher: Any, max_batch_size: int | None,
            ticket: lease.Ticket) -> list:
    """The part of ``run`` that holds the lease: resume, pack, launch, clean up its own specs."""
    # A committed study kept as one archive (pba_bench.packed) becomes folders again to resume into.
    unpacked = packed.unpack_own(sweep_dir)
    if unpacked is not None:
        print(f"pba-bench: unpacked {unpacked} files of {sweep_dir / packed.ARCHIVE} to resume into it", flush=True)
    pending = []  # (overrides, composed task config, run directory)
    for job, cfg, run_dir in composed:
        reason = sweep.incomplete_reason(run_dir, cfg) if cfg.resume else sweep.NOT_STARTED
        if reason is not None:
            if reason != sweep.NOT_STARTED:
                print(f"pba-bench: repairing {run_dir.resolve()}: {reason}", flush=True)
            pending.append((list(job), cfg, run_dir.resolve()))
    skipped = len(composed) - len(pending)
    if skipped:
        print(f"pba-bench: {skipped} of {len(composed)} runs already complete, skipped; "
              f"launching {len(pending)}", flush=True)
    OmegaConf.save(sweep_config, sweep_dir / "multirun.yaml")
    spec_dir = sweep_dir.resolve() / SPECS
    try:
        jobs = pack(pending, spec_dir, local_workers(sweep_config.hydra.launcher), ticket)
        return _launch_jobs(jobs, launcher, max_batch_size)
    finally:
        remove_specs(spec_dir, ticket.token)


def _launch_jobs(jobs: list[list[str]], launcher: Any, max_batch_size: int | None) -> list:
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


def write_report(sweep_dir: Path) -> None:
    """The sweep's report in its folder, and one line with the paths written; ``ReportError`` (a
    non-zero exit) if it cannot be written — the runs are kept, ``pba-bench-report`` retries it."""
    from pba_bench.report import report

    try:
        out = report([sweep_dir], sweep_dir)
    except NoRunsError:
        print(f"pba-bench: no training runs in {sweep_dir}: no report", flush=True)
        return
    except PbaBenchError as exc:
        raise ReportError(f"the sweep's runs are complete but its report failed: {exc}; run pba-bench-report "
                          f"{sweep_dir} once the cause is fixed") from None
    except OSError as exc:
        raise ReportError(f"the sweep's runs are complete but its report could not be written ({exc.strerror or exc}: "
                          f"{exc.filename or sweep_dir}); run pba-bench-report {sweep_dir} once the cause is fixed") from None
    for problem in out["problems"]:
        print(f"pba-bench-report: note: {problem}", flush=True)
    shown = ", ".join(str(p) for p in out["outputs"] if p.suffix in (".md", ".png"))
    print(f"pba-bench: report of {out['runs']} runs: {shown}", flush=True)


HIDDEN_OVERRIDES = ("batch_spec=", "hydra.sweep.subdir=")  # the sweeper's own, not the user's


def shown_overrides(overrides: list[str]) -> str:
    """A job's overrides as the user typed them (the packing ones left out)."""
    return " ".join(o for o in overrides if not o.startswith(HIDDEN_OVERRIDES))


# Why a cluster job was killed, from the error its launcher reports: submitit names the Slurm
# state and quotes the job's error stream, where slurmstepd says why it killed it (a memory kill
# by the accounting poller leaves the state FAILED, hence the text patterns); a time limit comes
# back from the job itself, which submitit warns before the limit and then gives up requeueing
# (if Slurm ends the job before its result is written, the state is FAILED and only the job's
# own log line, quoted in the error stream, says it had timed out).
KILLED = ((r"state: OUT_OF_MEMORY|exceeded memory limit", "it ran out of memory (hydra.launcher.mem_gb)"),
          (r"state: TIMEOUT|DUE TO TIME LIMIT|timed-out too many times|this job is timed-out|"
           r"timed-out and not checkpointable",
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


def local_workers(launcher_cfg: DictConfig) -> int:
    """How many jobs the launcher runs at once on this machine: its ``n_jobs`` (the joblib
    launcher's; a negative n meaning all cores + 1 + n, as joblib reads it); 1 for a launcher
    without one (the basic one runs jobs in turn; a cluster's jobs each get their own cores)."""
    n_jobs = launcher_cfg.get("n_jobs")
    if not isinstance(n_jobs, int) or n_jobs == 0:
        return 1
    return n_jobs if n_jobs > 0 else max(1, (os.cpu_count() or 1) + 1 + n_jobs)


SPECS = ".batches"  # a sweep folder's job specs, one JSON file per job, while its sweep runs
_SPEC_NAME = re.compile(r"^job-[0-9a-f]{8}-[0-9]{4,}$")


def spec_name(token: str, number: int) -> str:
    """A job spec's name: the lease token's first 8 hex digits and the job's number (no path, so an
    override ``batch_spec=<name>`` is safe whatever the sweep folder's path holds)."""
    return f"job-{token[:8]}-{number:04d}"  # "job-": a value Hydra never reads as a number (9565581e-0000)


def spec_path(sweep_dir: Path, name: str) -> Path:
    """The spec file ``batch_spec=<name>`` names in ``sweep_dir``; ``ConfigError`` for anything the
    sweeper would not have written."""
    if not _SPEC_NAME.match(str(name)):
        raise ConfigError(f"batch_spec={name} is not allowed: it is set by the sweeper on each job of a sweep "
                          "(the name of the file listing its runs); leave it unset")
    return Path(sweep_dir) / SPECS / f"{name}.json"


def remove_specs(spec_dir: Path, token: str) -> None:
    """Delete this sweep's own specs and job folders (its token's); older ones, committed with a
    study, stay as they are."""
    if spec_dir.is_dir():
        for old in spec_dir.glob(f"job-{token[:8]}-*"):
            shutil.rmtree(old) if old.is_dir() else old.unlink(missing_ok=True)
        if not any(spec_dir.iterdir()):
            spec_dir.rmdir()


def pack(pending: list, spec_dir: Path, workers: int = 1, ticket: lease.Ticket | None = None) -> list[list[str]]:
    """The jobs to launch, each a spec file listing its runs (and the lease ``ticket`` they write
    under): each group of compatible training runs (``sweep.batch_key``) in chunks of at most
    ``batch_size``; a ``batch_size`` of 1 or an experiment is a job of one run. A group that would fill
    fewer chunks than the launcher's ``workers`` is split into that many (still at most
    ``batch_size`` each): a resumed sweep with a few missing runs, or a ``batch_size`` above the
    sweep's size, uses every core."""
    token = ticket.token if ticket is not None else "0" * 16
    groups: dict = {}
    for index, (job, cfg, run_dir) in enumerate(pending, start=1):
        key = sweep.batch_key(cfg) if cfg.batch_size > 1 else None
        groups.setdefault(key if key is not None else f"solo:{index}", []).append((index, job, cfg, run_dir))
    chunks = []
    for key, members in groups.items():
        if key.startswith("solo:"):
            chunks.append(members)
            continue
        # Interleave, so that every chunk gets a mix of schemes and the parallel jobs take about
        # equally long (look-ahead agents cost one more forward pass per step); a run's results
        # do not depend on its batch-mates.
        n_chunks = max(-(-len(members) // members[0][2].batch_size), min(workers, len(members)))
        chunks.extend(members[c::n_chunks] for c in range(n_chunks))
    chunks.sort(key=lambda chunk: chunk[0][0])  # the sweep's order: [k/N] counts as the user typed it
    jobs = []
    for chunk in chunks:
        spec_dir.mkdir(parents=True, exist_ok=True)
        name = spec_name(token, len(jobs))
        spec = {"total": len(pending), "ticket": None if ticket is None else dataclasses.asdict(ticket),
                "members": [{"index": i, "run_dir": str(d), "overrides": j, "config": config.data(c)}
                            for i, j, c, d in chunk]}
        files.write_json(spec_dir / f"{name}.json", spec)  # JSON: a 2,000-run sweep's specs parse in ms
        jobs.append([*chunk[0][1], f"batch_spec={name}", f"hydra.sweep.subdir={SPECS}/{name}"])
    return jobs
