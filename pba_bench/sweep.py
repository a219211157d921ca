"""Run identity and completeness: what the sweeper needs to resume a sweep.

A stored run is complete when its ``summary.json`` exists and its stored resolved ``config.yaml``
equals the config the sweep would run now (keys that do not change results are ignored) and was
computed with the same numerics version.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from pba_bench import build, files
from pba_bench.errors import BatchMismatchError, SweepMismatchError

# Keys that name or present a run but never change what it computes.
NON_RESULT_KEYS = ("name", "progress", "resume", "batch_size", "batch_spec")
# Keys in which the members of one batched ac_nn job may differ: each agent has its own (and so
# its own potential, with any scheme.potential_kwargs.*).
BATCHABLE_KEYS = ("seed", "scheme.name", "scheme.potential", "algo.lr_actor", "algo.lr_critic")
BATCHABLE_PREFIXES = ("scheme.potential_kwargs.",)
# Algorithms whose packed members train in lockstep; the others run one after another.
LOCKSTEP_ALGOS = ("ac_nn",)


def result_config(cfg: DictConfig | dict) -> dict:
    """The resolved, result-relevant part of a task config, as plain nested dicts."""
    data = OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else dict(cfg)
    data.pop("hydra", None)
    data.pop(build.RECORD_KEY, None)
    for key in NON_RESULT_KEYS:
        data.pop(key, None)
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


def is_complete(run_dir: Path, cfg: DictConfig) -> bool:
    """True if ``run_dir`` holds a finished run of ``cfg``; raises ``SweepMismatchError`` if of another.

    A folder without ``summary.json`` (never started, or interrupted) is incomplete.
    """
    run_dir = Path(run_dir)
    if files.read_summary(run_dir) is None:
        return False
    stored_path = run_dir / files.CONFIG
    stored, record = build.read_recorded(stored_path) if stored_path.is_file() else ({}, dict(build.UNVERSIONED))
    stored = result_config(stored)
    if record["numerics_version"] != build.numerics_version(cfg):
        raise SweepMismatchError(
            f"{run_dir} holds a complete run computed with numerics version {record['numerics_version']} "
            f"(package {record['package_version']}); this code computes algo={cfg.algo.name} with version "
            f"{build.numerics_version(cfg)}, so its numbers would differ. Choose a new name=... for this "
            "sweep, or pass resume=false to retrain it in place")
    diff = differing_keys(stored, result_config(cfg))
    if diff:
        flat_stored, flat_wanted = flatten(stored), flatten(result_config(cfg))
        shown = ", ".join(f"{k}: {flat_stored.get(k, '<missing>')} -> {flat_wanted.get(k, '<missing>')}"
                          for k in diff[:5])
        raise SweepMismatchError(
            f"{run_dir} holds a complete run made with a different config ({shown}); choose a new "
            f"name=... for this sweep, or pass resume=false to retrain it in place")
    return True


def _shared(cfg: DictConfig) -> dict:
    """The flat result keys that lockstep members of one batch share (all but ``BATCHABLE_KEYS``)."""
    return {k: v for k, v in flatten(result_config(cfg)).items()
            if k not in BATCHABLE_KEYS and not k.startswith(BATCHABLE_PREFIXES)}


def batch_key(cfg: DictConfig) -> str | None:
    """Jobs with equal keys may share one packed job; None: never packed (experiments).

    Lockstep (ac_nn) members must agree on everything but ``BATCHABLE_KEYS``; members of other
    algorithms run one after another, so any training runs of them can share a job.
    """
    if cfg.task != "train":
        return None
    if cfg.algo.name not in LOCKSTEP_ALGOS:
        return f"sequential:{cfg.algo.name}"
    return repr(sorted(_shared(cfg).items()))


def check_batch(cfgs: list[DictConfig]) -> None:
    """``BatchMismatchError`` naming the first key on which lockstep members disagree (or a member
    that is not a training run); a batch of sequential members may mix anything."""
    first = cfgs[0]
    if any(c.task != "train" for c in cfgs):
        raise BatchMismatchError("task: only training runs (task=train) can be trained as a batch")
    if all(c.algo.name not in LOCKSTEP_ALGOS for c in cfgs):
        return
    shared = _shared(first)
    for i, cfg in enumerate(cfgs[1:], start=1):
        other = _shared(cfg)
        for key in sorted(shared.keys() | other.keys()):
            if shared.get(key, "<missing>") != other.get(key, "<missing>"):
                raise BatchMismatchError(
                    f"{key}: members of one lockstep batch must agree on it, but member 0 has "
                    f"{shared.get(key, '<missing>')} and member {i} has {other.get(key, '<missing>')} "
                    f"(they may differ only in {', '.join(BATCHABLE_KEYS)}, {BATCHABLE_PREFIXES[0]}*)")
