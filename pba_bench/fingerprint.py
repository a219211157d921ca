"""Which config keys name code a run depends on, and the SHA-256 of each user module among them.

A run depends on the functions its config names: its potential (``scheme.potential``, which the
scheme configs point at ``scheme.state_potential`` or ``scheme.action_potential``), an advice
reward (DPBA, PIES), a Q-table's initial potential (``algo.q_init``), a user's learner
(``algo.train``) and a user's env module (``env.id=module:Name-v0``). ``used_keys`` says which of
the scheme's potential keys a run reads; the others are recorded as null and are no part of its
identity (``unused_keys``). ``modules`` gives, for each key that names a module outside pba-bench
and outside installed packages (a user's file), the SHA-256 of that file; it goes into the run's
record, so a changed module is a one-line mismatch when a sweep resumes. pba-bench's own modules
are covered by numerics versions. Records made before this carry no fingerprint of their
potentials: they are not invalidated, and nothing can tell whether those modules changed since.
"""

from __future__ import annotations

import hashlib
import importlib.util
import sysconfig
from pathlib import Path

from pba_bench import schemes, tasks

POTENTIAL_KEYS = ("scheme.potential", "scheme.state_potential", "scheme.action_potential", "scheme.advice_reward")
_INSTALLED = {Path(p).resolve() for p in {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}}
_OURS = Path(__file__).resolve().parent


def value(cfg, dotted: str):
    """The value at a dotted key of nested config data (None where a part is missing)."""
    node = cfg
    for part in dotted.split("."):
        node = node.get(part) if isinstance(node, dict) or hasattr(node, "get") else None
        if node is None:
            return None
    return node


def used_keys(cfg) -> tuple[str, ...]:
    """The keys of ``POTENTIAL_KEYS`` a run of ``cfg`` reads (by what its scheme needs,
    ``schemes.SchemeSpec.potential``, ``algo.q_init`` and its task's ``TaskSpec.reads``)."""
    scheme = schemes.SCHEMES.get(value(cfg, "scheme.name"))
    needs = scheme.potential if scheme is not None else "none"
    used = []
    if needs in ("state", "action") and value(cfg, "scheme.potential") is not None:
        used += ["scheme.potential", f"scheme.{needs}_potential"]
    q_init = value(cfg, "algo.q_init")
    if q_init == "potential":
        used.append("scheme.state_potential")
    elif q_init == "action_potential":
        used.append("scheme.action_potential")
    if needs == "advice":
        used.append("scheme.advice_reward")
    task = tasks.TASKS.get(value(cfg, "task") or tasks.TRAIN)
    used += [f"scheme.{kind}_potential" for kind in (task.reads if task is not None else ())]
    return tuple(k for k in POTENTIAL_KEYS if k in used)


def unused_keys(cfg) -> tuple[str, ...]:
    """The potential keys a run of ``cfg`` never reads (recorded as null, left out of its identity)."""
    used = used_keys(cfg)
    return tuple(k for k in POTENTIAL_KEYS if k not in used)


def _module_of(value) -> str | None:
    """The module a ``pkg.module:name`` value names (None for another kind of value)."""
    if not isinstance(value, str) or ":" not in value:
        return None
    module = value.split(":", 1)[0].strip()
    return module or None


def module_file(module: str) -> Path | None:
    """The file of a user's module (not pba-bench's, not an installed package's), or None."""
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.origin or not Path(spec.origin).is_file():
        return None
    path = Path(spec.origin).resolve()
    if path.is_relative_to(_OURS) or any(path.is_relative_to(p) for p in _INSTALLED):
        return None
    return path


def code_keys(cfg) -> tuple[str, ...]:
    """Every key of ``cfg`` that names code its run calls."""
    keys = list(used_keys(cfg))
    if value(cfg, "algo.name") == "external":
        keys.append("algo.train")
    keys.append("env.id")
    return tuple(keys)


def modules(cfg) -> dict[str, str]:
    """``{key: SHA-256 of the user module's file}`` for each key of ``cfg`` that names one."""
    out = {}
    for key in code_keys(cfg):
        module = _module_of(value(cfg, key))
        path = module_file(module) if module else None
        if path is not None:
            out[key] = hashlib.sha256(path.read_bytes()).hexdigest()
    return out


def changed(record: dict, now: dict[str, str]) -> list[str]:
    """The keys whose module differs from the record's fingerprint (a record without fingerprints:
    none; ``learner_sha256``, written before ``modules``, stands for ``algo.train``)."""
    if "modules" not in record:  # made before module fingerprints: only a learner's was kept
        old = record.get("learner_sha256")
        return ["algo.train"] if old is not None and now.get("algo.train") != old else []
    recorded = dict(record["modules"] or {})
    return sorted(k for k in now.keys() | recorded.keys() if now.get(k) != recorded.get(k))
