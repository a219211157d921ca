"""One run: composed config -> trainer -> result -> files in the run directory."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from pba_bench import config as config_mod
from pba_bench import exact, files, metrics
from pba_bench.envs import puddle_jump as pj
from pba_bench.trainers import ac_tabular
from pba_bench.trainers.result import RunResult

TRAINERS = {"ac_tabular": ac_tabular.train}


def optimal_return(env: config_mod.PuddleJumpConfig) -> float | None:
    """J* of the fully observed env (the benchmark a converged policy must approach)."""
    model = pj.exact_model(env.p_jump, alias=False)
    return exact.optimal_return(model.P, model.R, model.start, model.terminal)


def convergence(env, result: RunResult) -> tuple[dict, int | None]:
    """The env's convergence rule: extra summary fields and ``episodes_to_converge`` (None if never)."""
    j_star = optimal_return(env)
    if j_star is None:
        return {"j_star": None, "converge_threshold": None}, None
    threshold = env.converge_fraction * j_star
    n = metrics.episodes_to_converge_by_return(result.curve["env_return"], env.converge_window, threshold)
    return {"j_star": j_star, "converge_threshold": threshold}, n


def run(cfg: DictConfig, run_dir: Path, on_progress: Callable[[int], None] | None = None) -> dict:
    """Validate ``cfg``, train, and write the run directory; returns the summary written."""
    config_mod.validate(cfg)
    env, scheme, algo = config_mod.to_objects(cfg)
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    # A stale summary would mark a half-rewritten run complete: drop it before anything else.
    (run_dir / files.SUMMARY).unlink(missing_ok=True)
    files.write_atomic(run_dir / files.CONFIG, OmegaConf.to_yaml(cfg, resolve=True))
    tic = time.perf_counter()
    result = TRAINERS[algo.name](env, scheme, algo, int(cfg.seed), int(cfg.episodes), on_progress)
    wall = time.perf_counter() - tic
    files.write_atomic(run_dir / files.CURVE, files.curve_csv_text(result.curve))
    extra, n_conv = convergence(env, result)
    summary = {"status": result.status, **metrics.summarize(result.curve, n_conv), **extra,
               "timing": {"wall_s": wall, "steps_per_s": result.env_steps / wall if wall > 0 else None}}
    files.write_json(run_dir / files.SUMMARY, summary)
    return summary


def one_line(summary: dict) -> str:
    """A short human summary of a run."""
    conv = summary["episodes_to_converge"]
    return (f"return(first 100)={summary['mean_return_first_100']:.2f}  "
            f"success(last 50)={summary['success_rate_last_50']:.0%}  "
            f"converged={'at episode ' + str(conv) if conv else 'no'}  "
            f"{summary['env_steps']} steps in {summary['timing']['wall_s']:.2f}s")
