"""Run identity and completeness: what the sweeper needs to resume a sweep.

A stored run is complete when its record is intact (``summary.json`` and ``config.yaml`` parse, the
config matches its checksum, the curve has the expected columns and one row per episode), its
stored resolved config equals the config the sweep would run now (keys that do not change
results are ignored) and it was computed with the same numerics version.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from pba_bench import build, config, files, fingerprint, metrics
from pba_bench.envs import registry as envs
from pba_bench.errors import BatchMismatchError, DamagedRunError, SummaryMismatchError, SweepMismatchError
from pba_bench.trainers import registry as algos
from pba_bench.trainers.result import columns_for

# Keys that name or present a run but never change what it computes; conf/config.yaml's
# hydra.job.config.override_dirname.exclude_keys lists them (tests/test_config_defaults.py ties the two).
NON_RESULT_KEYS = ("name", "progress", "resume", "batch_size", "batch_spec", "save_policy", "save_every", "logger",
                   "diagnostics")


def result_config(cfg: DictConfig | dict) -> dict:
    """The resolved, result-relevant part of a task config, as plain nested dicts."""
    data = OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else dict(cfg)
    data.pop("hydra", None)
    data.pop(build.RECORD_KEY, None)
    for key in NON_RESULT_KEYS:
        data.pop(key, None)
    for key in fingerprint.unused_keys(data):  # recorded as null: no part of what the run computed
        group, leaf = key.split(".")
        if isinstance(data.get(group), dict):
            data[group] = {k: v for k, v in data[group].items() if k != leaf}
    return data


def flatten(d: dict, prefix: str = "") -> dict:
    """Nested dicts -> one dict with dotted keys (``{'env': {'p_jump': 0.2}}`` -> ``{'env.p_jump': 0.2}``)."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def differing_keys(stored: dict, wanted: dict) -> list[str]:
    """Dotted keys whose values differ between two config dicts (present in either)."""
    a, b = flatten(stored), flatten(wanted)
    return sorted(k for k in a.keys() | b.keys() if a.get(k, "<missing>") != b.get(k, "<missing>"))


NOT_STARTED = "not started"  # no summary.json and no curve: never started, or interrupted in training
SUMMARY_KEYS = ("status", "episodes", "env_steps", "mean_return_first_100", "success_rate_last_50",
                "converged", "episodes_to_converge")  # what a training run's summary always holds


def expected_episodes(summary: dict, cfg: DictConfig) -> int:
    """The curve rows a finished run of ``cfg`` has: ``episodes``, or under a step budget
    (``max_env_steps``) the episodes that ended within it, as its summary counts them."""
    return int(cfg.episodes) if cfg.get("max_env_steps") is None else int(summary["episodes"])


def check_summary(summary: dict, cfg: DictConfig) -> None:
    """``DamagedRunError`` unless a training run's summary holds ``SUMMARY_KEYS`` and the
    config's budget: its episode count, or under ``max_env_steps`` its env steps (experiments'
    summaries have their own keys)."""
    if cfg.task != "train":
        return
    lacking = [k for k in SUMMARY_KEYS if k not in summary]
    if lacking:
        raise DamagedRunError(f"{files.SUMMARY} lacks {', '.join(lacking)}")
    if cfg.get("max_env_steps") is not None:
        if summary["env_steps"] != int(cfg.max_env_steps):
            raise DamagedRunError(f"{files.SUMMARY} says {summary['env_steps']} env steps, the config's "
                                  f"max_env_steps {cfg.max_env_steps}")
        if "final_eval_return" not in summary:
            raise DamagedRunError(f"{files.SUMMARY} lacks final_eval_return (a step-budget run ends with one)")
    elif summary["episodes"] != int(cfg.episodes):
        raise DamagedRunError(f"{files.SUMMARY} says {summary['episodes']} episodes, the config {cfg.episodes}")


# What a summary derives from its curve alone, with the env's convergence rule (a step budget's
# env_steps also counts unfinished episodes, and env_steps_to_converge needs every env's steps).
DERIVED_KEYS = ("episodes", "mean_return_first_100", "success_rate_last_50", "mean_return_last_10", "converged",
                "episodes_to_converge")


def check_against_curve(summary: dict, curve, cfg) -> None:
    """``DamagedRunError`` unless the summary's statistics are what its curve (a table, as read)
    gives: a curve or summary edited in value but not in shape is caught here."""
    columns = {c: curve[c].to_numpy() for c in curve.columns if c != "episode"}
    env_spec = envs.spec(cfg.env.name)
    derived = metrics.summarize(columns, env_spec.convergence(env_spec.schema(**config.data(cfg.env)), columns))
    if cfg.get("max_env_steps") is None and "env_steps" in summary:
        derived_keys = (*DERIVED_KEYS, "env_steps")
    else:
        derived_keys = DERIVED_KEYS
    for key in derived_keys:
        if key in summary and key in derived and summary[key] != derived[key] and \
                not (isinstance(summary[key], float) and summary[key] != summary[key] and derived[key] != derived[key]):
            raise SummaryMismatchError(f"{files.SUMMARY} says {key}={summary[key]!r}, its {files.CURVE} gives "
                                       f"{derived[key]!r} (one of them was edited)")


def _check_record(run_dir: Path, cfg: DictConfig, summary: dict) -> None:
    """``DamagedRunError`` naming the first damaged part of a finished run of ``cfg``."""
    check_summary(summary, cfg)
    if cfg.task != "train" or files.curve_pruned(run_dir):
        return
    episodes = expected_episodes(summary, cfg)
    curve = files.read_curve(run_dir)
    expected = ["episode", *columns_for(cfg.env.name), *summary.get("extra_columns", [])]
    if list(curve.columns) != expected:
        raise DamagedRunError(f"{files.CURVE} has columns {list(curve.columns)}, expected {expected}")
    if len(curve) != episodes or curve.isna().to_numpy().any() or \
            curve["episode"].tolist() != list(range(1, episodes + 1)):
        raise DamagedRunError(f"{files.CURVE} has {len(curve)} rows or gaps, expected episodes 1..{episodes}")
    check_against_curve(summary, curve, cfg)


def incomplete_reason(run_dir: Path, cfg: DictConfig) -> str | None:
    """Why ``run_dir`` does not hold a finished run of ``cfg``: None if it does; ``NOT_STARTED``
    if it has no ``summary.json`` and no curve; otherwise the damage found (the run is to be
    repaired by retraining it in place).

    Raises ``SweepMismatchError`` if it holds an intact finished run of another config or
    numerics version.
    """
    run_dir = Path(run_dir)
    if not (run_dir / files.SUMMARY).exists():
        if cfg.task != "train" or not files.curve_path(run_dir).exists():
            return NOT_STARTED
        return f"{files.SUMMARY} missing"
    try:
        summary = files.read_summary(run_dir)
        stored, record = build.read_recorded_data(run_dir / files.CONFIG)
    except DamagedRunError as exc:
        return str(exc)
    stored = result_config(stored)
    if record["numerics_version"] != build.numerics_version(cfg):
        raise SweepMismatchError(
            f"{run_dir} holds a complete run computed with numerics version {record['numerics_version']} "
            f"(package {record['package_version']}); this code computes algo={cfg.algo.name} with version "
            f"{build.numerics_version(cfg)}, so its numbers would differ. Choose a new name=... for this "
            "sweep, or pass resume=false to retrain it in place")
    changed = fingerprint.changed(record, fingerprint.modules(cfg))
    if changed:
        shown = ", ".join(f"{k}={fingerprint.value(cfg, k)}" for k in changed)
        raise SweepMismatchError(
            f"{run_dir} holds a complete run made with another version of the code it calls ({shown}: its "
            "module's file changed since); choose a new name=... for this sweep, or pass resume=false to retrain "
            "it in place")
    diff = differing_keys(stored, result_config(cfg))
    if diff:
        flat_stored, flat_wanted = flatten(stored), flatten(result_config(cfg))
        shown = ", ".join(f"{k}: {flat_stored.get(k, '<missing>')} -> {flat_wanted.get(k, '<missing>')}"
                          for k in diff[:5])
        raise SweepMismatchError(
            f"{run_dir} holds a complete run made with a different config ({shown}); choose a new "
            f"name=... for this sweep, or pass resume=false to retrain it in place")
    try:  # the same config: now its summary and curve must be whole
        _check_record(run_dir, cfg, summary)
    except DamagedRunError as exc:
        return str(exc)
    return None


def is_complete(run_dir: Path, cfg: DictConfig) -> bool:
    """True if ``run_dir`` holds an intact finished run of ``cfg`` (see ``incomplete_reason``)."""
    return incomplete_reason(run_dir, cfg) is None


def _batchable(key: str, patterns: tuple[str, ...]) -> bool:
    """Whether a flat key is one of ``patterns`` (``prefix.*`` matches every key under ``prefix``)."""
    return any(key == p or (p.endswith(".*") and key.startswith(p[:-1])) for p in patterns)


def _shared(cfg: DictConfig) -> dict:
    """The flat result keys that lockstep members of one batch share (all but the algo's ``batchable_keys``)."""
    patterns = algos.spec(cfg.algo.name).batchable_keys
    return {k: v for k, v in flatten(result_config(cfg)).items() if not _batchable(k, patterns)}


def batch_key(cfg: DictConfig) -> str | None:
    """Jobs with equal keys may share one packed job; None: never packed (experiments).

    Members of a lockstep learner must agree on everything but its ``batchable_keys``; members of
    other learners run one after another, so any training runs of them can share a job.
    """
    if cfg.task != "train":
        return None
    if not algos.spec(cfg.algo.name).lockstep:
        return f"sequential:{cfg.algo.name}"
    return repr(sorted(_shared(cfg).items()))


def check_batch(cfgs: list[DictConfig]) -> None:
    """``BatchMismatchError`` naming the first key on which lockstep members disagree (or a member
    that is not a training run); a batch of sequential members may mix anything."""
    first = cfgs[0]
    if any(c.task != "train" for c in cfgs):
        raise BatchMismatchError("task: only training runs (task=train) can be trained as a batch")
    if all(not algos.spec(c.algo.name).lockstep for c in cfgs):
        return
    shared = _shared(first)
    batchable = algos.spec(first.algo.name).batchable_keys
    for i, cfg in enumerate(cfgs[1:], start=1):
        other = _shared(cfg)
        for key in sorted(shared.keys() | other.keys()):
            if shared.get(key, "<missing>") != other.get(key, "<missing>"):
                raise BatchMismatchError(
                    f"{key}: members of one lockstep batch must agree on it, but member 0 has "
                    f"{shared.get(key, '<missing>')} and member {i} has {other.get(key, '<missing>')} "
                    f"(they may differ only in {', '.join(batchable)})")
