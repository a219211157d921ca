"""Console entry point ``pba-bench``: range rewrite, Hydra app, one-line errors.

The Hydra task function is a thin layer over ``pba_bench.runner.run``.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.core.plugins import Plugins
from hydra.errors import HydraException, MissingConfigException
from hydra.types import RunMode
from omegaconf import DictConfig
from omegaconf.errors import OmegaConfBaseException
from tqdm import tqdm

from hydra_plugins.pba_bench_sweeper.pba_sweeper import PbaSweeper
from pba_bench import build, config, console, files, lease, runner, sweeper
from pba_bench.errors import ConfigError, PbaBenchError

_INT_RANGE = re.compile(r"^(\d+)-(\d+)$")
RANGE_KEYS = ("seed",)  # integer keys whose values may be written as inclusive ranges a-b


def config_dir() -> str:
    """The config root: ``pba_bench/conf`` inside a wheel, the repo's top-level ``conf/`` otherwise."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "conf", here.parent / "conf"):
        if (candidate / "config.yaml").is_file():
            return str(candidate)
    raise FileNotFoundError(f"no config.yaml in {here / 'conf'} or {here.parent / 'conf'}")


def rewrite_ranges(argv: list[str]) -> list[str]:
    """Rewrite ``seed=0-9`` (inclusive; items may be mixed: ``seed=0-2,7``) into ``seed=0,1,...,9``.

    Only the keys in ``RANGE_KEYS`` are touched; other values such as ``name=2024-01`` stay as typed.
    """
    out = []
    for arg in argv:
        key, sep, value = arg.partition("=")
        if sep and key.lstrip("+") in RANGE_KEYS and any(_INT_RANGE.match(v) for v in value.split(",")):
            items = []
            for v in value.split(","):
                m = _INT_RANGE.match(v)
                if not m:
                    items.append(v)
                    continue
                lo, hi = int(m.group(1)), int(m.group(2))
                if lo > hi:
                    raise ConfigError(f"{key}={value} is not allowed: a range a-b needs a <= b")
                if hi - lo + 1 > sweeper.MAX_JOBS:
                    raise ConfigError(f"{key}={value} is not allowed: a range of {hi - lo + 1:,} values; a sweep "
                                      f"runs at most {sweeper.MAX_JOBS:,} jobs")
                items.extend(str(i) for i in range(lo, hi + 1))
            arg = f"{key}={','.join(items)}"
        out.append(arg)
    return out


def _progress_name(cfg: DictConfig) -> str:
    if cfg.task != "train":
        return f"experiment {cfg.task} ({cfg.env.name})"
    return f"{cfg.env.name} {cfg.scheme.name} {cfg.algo.name} seed={cfg.seed}"


def task(cfg: DictConfig) -> dict | list[dict]:
    """Hydra task: train one run (or a packed job's runs) into Hydra's output directory and print
    a one-line summary of each."""
    hc = HydraConfig.get()
    # A single run reports an error in one line here. In a sweep it stays an exception: Hydra
    # records the job as failed, the other jobs go on, and the sweeper reports it in one line.
    with one_line_errors() if hc.mode == RunMode.RUN else contextlib.nullcontext():
        if cfg.batch_spec or hc.mode == RunMode.MULTIRUN:  # every job of a sweep is a spec the sweeper wrote
            return _run_packed(sweeper.spec_path(Path(hc.sweep.dir), str(cfg.batch_spec)))
        cfg = build.with_presets(cfg, hc.overrides.task)
        run_dir = Path(hc.runtime.output_dir)
        show_bar = cfg.progress and hc.mode == RunMode.RUN and cfg.task == "train"
        # disable=None: tqdm shows the bar only on a terminal.
        steps = cfg.get("max_env_steps")  # a step budget's progress is in env steps
        with tqdm(total=int(cfg.episodes if steps is None else steps), unit="ep" if steps is None else "step",
                  disable=None if show_bar else True, leave=False, file=sys.stderr, desc=str(cfg.scheme.name)) as bar:
            summary = runner.run(cfg, run_dir, on_progress=lambda n: bar.update(n - bar.n))
    print(f"{_progress_name(cfg)}: {runner.one_line(summary, cfg.env.name)}", flush=True)
    if hc.mode == RunMode.RUN:
        print(f"  run directory: {run_dir}", flush=True)
    return summary


@contextlib.contextmanager
def one_line_errors() -> Iterator[None]:
    """Turn a ``PbaBenchError`` or a Hydra/OmegaConf config error into one line on stderr, exit 2.

    Used around the whole app and inside a single run's task function: there, SystemExit passes
    Hydra's job wrapper untouched, so the user sees only this line.
    """
    try:
        yield
    except PbaBenchError as exc:
        message = str(exc)
    except (HydraException, OmegaConfBaseException) as exc:
        message = one_line_error(exc)
    else:
        return
    print(f"pba-bench: error: {message}", file=sys.stderr)
    sys.exit(2)


def _run_packed(spec_path: Path) -> list[dict]:
    """A sweep's job: train the runs its spec lists, under its sweep's lease (a job whose sweep is
    gone writes nothing, and a job process beside a dead owner ends), printing ``[k/N] run: summary``."""
    if not spec_path.is_file():
        raise ConfigError(f"batch_spec={spec_path.stem} is not allowed: no such job spec in {spec_path.parent} "
                          "(the sweeper sets it on each job of a sweep and removes it after); leave it unset")
    spec = json.loads(spec_path.read_text())
    ticket = lease.Ticket(**spec["ticket"]) if spec.get("ticket") else None
    if ticket is not None:
        ticket.watch()  # first: a job process that finds its owner gone must end, not wait for work
        ticket.check()
    members = [(config.plain(m["config"]), Path(m["run_dir"]), list(m["overrides"])) for m in spec["members"]]

    def announce(i: int, summary: dict) -> None:
        m = spec["members"][i]
        print(f"[{m['index']}/{spec['total']}] {Path(m['run_dir']).name}: "
              f"{runner.one_line(summary, m['config']['env']['name'])}", flush=True)

    return runner.run_batch(members, announce, ticket)


def one_line_error(exc: BaseException) -> str:
    """A user-facing single line for a config or composition error."""
    if isinstance(exc, MissingConfigException) and exc.options and exc.missing_cfg_file:
        group, _, choice = exc.missing_cfg_file.rpartition("/")
        allowed = sorted(o for o in exc.options if not o.endswith("_schema"))
        return f"{group}={choice} is not a known choice; allowed: {', '.join(allowed)}"
    lines = str(exc).strip().splitlines() or [type(exc).__name__]
    text = lines[0]
    if text.endswith(":") and len(lines) > 1:  # "... raised while composing config:" then the reason
        text = f"{text} {lines[1].strip()}"
    if text.startswith("In 'setting/") and "ConfigKeyError" in text:
        text += f" (setting=authors_code is defined for {config.authors_code_pairs()}; see docs/configuration.md#settings)"
    # Hydra's fix for a new key ("To append to your config use +key=value") is worth the line.
    hint = next((f"; {line.strip()}" for line in lines[1:] if line.startswith("To append")), "")
    cause = exc.__cause__
    if isinstance(cause, OmegaConfBaseException):
        detail = str(cause).strip().splitlines()[0]
        key = getattr(cause, "full_key", None)
        return f"{text}: {detail}" + (f" (key: {key})" if key else "") + hint
    return text + hint


THREAD_VARS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMBA_NUM_THREADS")


def pin_threads_for_launcher(argv: list[str]) -> None:
    """With a parallel or cluster launcher, give every worker one BLAS/torch/numba thread.

    Workers inherit the environment, and these variables are read when those libraries load,
    so they are set here, before any worker starts (a user's own setting wins).
    """
    if any(a.startswith("hydra/launcher=") and a.split("=", 1)[1] != "basic" for a in argv):
        for var in THREAD_VARS:
            os.environ.setdefault(var, "1")


HELP_EXAMPLES = (
    ("pba-bench", "look-back PBA on the paper's gridworld, seed 0 (seconds)"),
    ("pba-bench env=cartpole scheme=pbrs", "PBRS on CartPole-v1 with the env's default learner (ac_nn)"),
    ("pba-bench -m scheme=none,pbrs,ahead,back seed=0-9 name=quick", "a sweep of 40 runs, then its report"),
)
BUILT_IN_CHOICES = {"hydra/launcher": ["basic", "submitit_local"]}  # Hydra's and its plugins', beside conf/


def _defaults(path: Path) -> dict[str, str | None]:
    """The group choices a config file's defaults list makes (``override /algo@_global_.algo: x`` as ``algo``)."""
    out: dict[str, str | None] = {}
    for entry in files.yaml_data(path.read_text()).get("defaults", []):
        if isinstance(entry, dict):
            for key, value in entry.items():
                out[key.removeprefix("override ").lstrip("/").split("@")[0]] = value
    return out


def config_groups(conf: Path) -> dict[str, tuple[list[str], str | None]]:
    """Each config group under ``conf`` -> (its choices, the default ``config.yaml`` picks), from the
    files alone (the ``*_schema`` entries live in Hydra's ConfigStore, not in files)."""
    defaults = _defaults(conf / "config.yaml")
    choices: dict[str, list[str]] = {}
    for path in sorted(conf.rglob("*.yaml")):
        group = path.parent.relative_to(conf).as_posix()
        if group != ".":
            choices.setdefault(group, []).append(path.stem)
    for group, extra in BUILT_IN_CHOICES.items():
        choices[group] = extra + choices.get(group, [])
    # conf/<group>/<choice>/<env>.yaml is that choice's file per env (conf/setting/authors_code/),
    # which config.yaml picks by the env: not a group of its own
    per_env = [g for g in choices if g.rpartition("/")[2] in choices.get(g.rpartition("/")[0], [])]
    return {g: (c, defaults.get(g)) for g, c in sorted(choices.items()) if g not in per_env}


def per_env_files(conf: Path) -> dict[str, list[str]]:
    """``group=choice`` -> the envs it has a file for under ``conf/<group>/<choice>/`` (e.g.
    ``setting=authors_code`` -> puddle_jump, mountain_car)."""
    groups = config_groups(conf)
    return {f"{g}={c}": sorted(p.stem for p in (conf / g / c).glob("*.yaml"))
            for g, (choices, _) in groups.items() for c in choices if (conf / g / c).is_dir()}


def help_text() -> str:
    """``pba-bench --help``: what the tool does, its config groups and choices, three examples."""
    conf = Path(config_dir())
    groups = config_groups(conf)
    width = max(len(g) for g in groups)
    lines = ["usage: pba-bench [-m] [key=value ...]", "",
             "Train and compare reward shaping and potential-based advice (Xiao et al., CDC 2019): one run, or",
             "with -m a sweep over every combination of comma-separated values, validated before any job starts.",
             "", "config groups (group=choice):"]
    for group, (choices, default) in groups.items():
        shown = ", ".join(f"{c} (default)" if c == default else c for c in choices)
        lines.append(f"  {group:<{width}}  {shown}")
    own = {p.stem: _defaults(p).get("algo") for p in sorted((conf / "env").glob("*.yaml"))}
    by_algo: dict[str, list[str]] = {}
    for env, algo in own.items():
        if algo:
            by_algo.setdefault(algo, []).append(env)
    lines += [f"  {' ' * width}  {choice} is defined for env={', '.join(envs)}"
              for choice, envs in per_env_files(conf).items()]
    lines += ["", *textwrap.wrap("Each env picks its default learner (" + "; ".join(
        f"{', '.join(envs)}: {algo}" for algo, envs in sorted(by_algo.items())) + "); algo= wins.", 100)]
    lines += ["", "Any key is an override too (env.p_jump=0.5, algo.lr_actor=0.01, episodes=50); seed=0-9 is a",
              "range. Keys and what each does: docs/configuration.md.", "", "examples:"]
    lines += [f"  {command:<62}  {what}" for command, what in HELP_EXAMPLES]
    lines += ["", "pba-bench --cfg job [key=value ...] prints the composed config; --hydra-help shows Hydra's flags."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """``pba-bench [overrides...]``: the Hydra app, with clean one-line errors for bad input."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--help" in argv or "-h" in argv:
        print(help_text())
        return
    console.use_working_folder_modules()
    build.register_configs()
    # Hydra finds plugins by scanning the `hydra_plugins` namespace, which an editable install
    # (setuptools' import-hook finder) hides from it; registering explicitly works for any install.
    Plugins.instance().register(PbaSweeper)
    # Let Hydra raise instead of printing stripped tracebacks, so that every config mistake,
    # whether Hydra or we catch it, reaches the user as one line.
    os.environ["HYDRA_FULL_ERROR"] = "1"
    with console.commands("pba-bench"), one_line_errors():
        argv = rewrite_ranges(argv)
        pin_threads_for_launcher(argv)
        sys.argv = [sys.argv[0] if sys.argv else "pba-bench", *argv]
        hydra.main(config_path=config_dir(), config_name="config", version_base="1.3")(task)()


if __name__ == "__main__":
    main()
