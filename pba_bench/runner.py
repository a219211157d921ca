"""One run: composed config -> trainer -> result -> files in the run directory."""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable
from pathlib import Path

from omegaconf import DictConfig

from pba_bench import build, config, console, files, lease, metrics, sweep, tasks, tensorboard_log
from pba_bench.errors import LearnerError
from pba_bench.envs import registry
from pba_bench.trainers import saved
from pba_bench.trainers.run import Run
from pba_bench.trainers.result import RunResult


def convergence(run: Run, result: RunResult) -> dict:
    """The env's convergence rule (its spec's ``convergence``): ``converged`` (None when the env
    has no rule), ``episodes_to_converge`` and the rule's own fields."""
    return run.env_spec.convergence(run.env, result.curve)


def _prepare(cfg: config.Plain | DictConfig, run_dir: Path) -> Path:
    """Make ``run_dir`` ready: no stale summary (which would mark a half-rewritten run complete),
    nothing in the way of the record's files (a damaged folder may hold a directory there), no
    stale temp files, the resolved config written."""
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    for name in (files.SUMMARY, files.CURVE, files.CONFIG, files.EVAL, files.DIAGNOSTICS):
        if (run_dir / name).is_dir():
            shutil.rmtree(run_dir / name)
    (run_dir / files.SUMMARY).unlink(missing_ok=True)
    # What a retrain may not write again must not survive from an old run: evaluation points,
    # diagnostics, a saved policy, TensorBoard events.
    (run_dir / files.EVAL).unlink(missing_ok=True)
    (run_dir / files.DIAGNOSTICS).unlink(missing_ok=True)
    saved.remove(run_dir)
    tensorboard_log.remove(run_dir)
    files.remove_stale_temporaries(run_dir)
    files.write_atomic(run_dir / files.CONFIG, build.record_text(cfg))
    return run_dir


def _finish(run_dir: Path, run: Run, result: RunResult, wall: float, extra_timing: dict | None = None) -> dict:
    """Write the curve, ``eval.csv`` (with evaluation), ``diagnostics.csv``, the saved policy
    (``save_policy``), TensorBoard events (``logger=tensorboard``), then the summary (last: it marks
    the run complete; the files before it other than the curve are not part of completeness)."""
    files.write_atomic(run_dir / files.CURVE, files.curve_csv_text(result.curve))
    evaluated = {}
    if result.evaluation is not None:
        files.write_atomic(run_dir / files.EVAL, files.table_csv_text(result.evaluation))
        evaluated = metrics.summarize_evaluation(result.evaluation)
    # Curve columns a learner adds (a user's learner's own keys): recorded, so that the completeness
    # check of a resumed sweep expects them.
    extra = {"extra_columns": list(result.extra_columns)} if result.extra_columns else {}
    if result.diverged_at is not None:
        extra["diverged_at"] = result.diverged_at
    if result.diagnostics:
        files.write_atomic(run_dir / files.DIAGNOSTICS, files.curve_csv_text(result.diagnostics))
    if run.save_policy:
        saved.write(run_dir, result, build.config_digest(run_dir / files.CONFIG))
    if run.logger == "tensorboard":
        tensorboard_log.write(run_dir, run, result)
    summary = {"status": result.status, **metrics.summarize(result.curve, convergence(run, result), result.env_steps,
                                                                 result.episode_end_steps), **evaluated,
               **extra, "timing": {"wall_s": wall, "steps_per_s": result.env_steps / wall if wall > 0 else None,
                                   **(extra_timing or {})}}
    return files.write_summary(run_dir, summary)


def run(cfg: config.Plain | DictConfig, run_dir: Path, on_progress: Callable[[int], None] | None = None) -> dict:
    """Build ``cfg``'s ``Run`` (``build.make_run``: every check before any work), run its task, and
    write the run directory; returns the summary written."""
    run = build.make_run(cfg)
    run_dir = _prepare(cfg, run_dir)
    if run.task == "train":
        tic = time.perf_counter()
        result = _learner_code(lambda: run.algo_spec.train(run, on_progress))
        return _finish(run_dir, run, result, time.perf_counter() - tic)
    return run_task(run, run_dir)


def run_task(run: Run, run_dir: Path) -> dict:
    """An experiment's ``Run`` (not training): its summary, written into the prepared ``run_dir``."""
    tic = time.perf_counter()
    summary = {"task": run.task, **tasks.spec(run.task).execute(run)}
    summary["timing"] = {"wall_s": time.perf_counter() - tic, "steps_per_s": None}
    return files.write_summary(run_dir, summary)


def _learner_code(train: Callable[[], RunResult | list[RunResult]]):
    """``train()``, with a learner's ``sys.exit`` turned into the error it is (a run that exits
    early has no result: it must not end a sweep as a success)."""
    try:
        return train()
    except SystemExit as exc:
        if console.terminated():  # the signal's, on its way out
            raise
        raise LearnerError(f"the learner called sys.exit({exc.code!r}) during training: a learner returns its "
                           "result, it does not exit") from None


def run_batch(members: list[tuple[config.Plain | DictConfig, Path, list[str]]],
              announce: Callable[[int, dict], None] | None = None, ticket: lease.Ticket | None = None) -> list[dict]:
    """Train a sweep job's runs, each into its own ordinary run directory; ``announce(i, summary)`` per run.

    Each member is (resolved config, run directory, its overrides). Members of a lockstep learner
    (its spec's ``batch_trainer``) train together in one call and must agree on all but its
    ``batchable_keys`` (``BatchMismatchError`` naming the key otherwise, before any work); each is
    written as soon as it finishes. The others, experiments among them, run one after another.
    Each directory also gets the ``.hydra/`` record a solo run would have (``config.yaml``,
    ``overrides.yaml``). With a ``ticket``, nothing is written once its sweep's lease is lost.
    """
    runs = [build.make_run(cfg) for cfg, _, _ in members]
    if runs[0].task == "train":  # an experiment is a job of its own
        sweep.check_batch([cfg for cfg, _, _ in members])
    guard = ticket.check if ticket is not None else (lambda: None)
    dirs = []
    for cfg, run_dir, overrides in members:
        guard()
        run_dir = _prepare(cfg, run_dir)
        (run_dir / ".hydra").mkdir(exist_ok=True)
        files.write_atomic(run_dir / ".hydra" / "config.yaml", files.yaml_text(config.data(cfg)))
        files.write_atomic(run_dir / ".hydra" / "overrides.yaml", files.yaml_text(list(overrides)))
        dirs.append(run_dir)
    summaries: dict[int, dict] = {}

    def done(i: int, result: RunResult, wall: float, timing: dict | None = None) -> None:
        guard()
        summaries[i] = _finish(dirs[i], runs[i], result, wall, timing)
        if announce:
            announce(i, summaries[i])

    if runs[0].task == "train" and runs[0].algo_spec.lockstep:
        episodes = runs[0].episodes
        tenth = max(1, episodes // 10)
        tic = time.perf_counter()

        def progress(n_done: int) -> None:  # a batch runs for minutes: say how far its slowest run is
            if n_done % tenth == 0 and n_done < episodes:
                print(f"  batch of {len(members)} runs: {n_done}/{episodes} episodes done by every run "
                      f"({time.perf_counter() - tic:.0f}s)", flush=True)

        try:
            _learner_code(lambda: runs[0].algo_spec.train_batch(
                runs, progress, lambda i, result: done(i, result, time.perf_counter() - tic,
                                                       {"batch_size": len(members)})))
        except BaseException:
            left = [d.name for i, d in enumerate(dirs) if i not in summaries]
            if left:
                print(f"pba-bench: a lockstep batch stopped with {len(left)} of its {len(dirs)} runs unfinished; "
                      f"rerunning the sweep retrains them from their start: {', '.join(left)}", file=sys.stderr,
                      flush=True)
            raise
        return [summaries[i] for i in range(len(dirs))]
    for i, (cfg, run) in enumerate(zip((m[0] for m in members), runs)):
        if run.task != "train":
            guard()
            summaries[i] = run_task(run, dirs[i])
            if announce:
                announce(i, summaries[i])
            continue
        tic = time.perf_counter()
        result = _learner_code(lambda: run.algo_spec.train(run))
        done(i, result, time.perf_counter() - tic)
    return [summaries[i] for i in range(len(dirs))]


def one_line(summary: dict, env_name: str | None = None) -> str:
    """A short human summary of a run (a few lines for the experiments); ``env_name`` says whether the
    share of episodes ended by termination reads as success (the paper's envs) or not."""
    task = summary.get("task", tasks.TRAIN)
    if task != tasks.TRAIN:
        return tasks.spec(task).describe(summary)
    conv = summary["episodes_to_converge"]
    ended = "success" if env_name is None or registry.spec(env_name).termination_is_success else "terminated"
    converged = ("at episode " + str(conv) if conv else "no") if summary["converged"] is not None else "n/a (no threshold)"
    status = "" if summary["status"] == "ok" else f"[{summary['status'].upper()}] "
    final = summary.get("final_eval_return")
    return status + (f"return(first 100)={summary['mean_return_first_100']:.2f}  "
            f"{ended}(last 50)={summary['success_rate_last_50']:.0%}  "
            f"converged={converged}  " + ("" if final is None else f"final eval={final:.2f}  ") +
            f"{summary['env_steps']} steps in {summary['timing']['wall_s']:.2f}s")
