"""``pba-bench-eval RUN_DIR|SWEEP_DIR ...``: play a run's saved policy again, film it, map it.

For each run (a run directory, or every run below a folder) this loads the saved policy
(``pba_bench.trainers.saved``) into the env of the run's own recorded config and plays
``--episodes N`` episodes, greedy (the argmax / the Gaussian's mean, as the run's evaluation
points play it) or ``--sample`` (the policy it trained with), on the evaluation seeds of the run
(``SeedSequence([seed, 2])``; ``--seed`` picks another stream). It prints the mean return and
the success share with 95 % intervals and writes ``eval_<N>.csv`` (one row per episode;
``eval_<N>_sample.csv`` with ``--sample``, ``..._snapshot<K>`` for a snapshot) in the run
directory: the same seed gives the same bytes. ``--video`` films the first ``--video-episodes``
of those episodes (the same seeds; greedy: the same episodes) into ``videos/*.mp4`` with
gymnasium's ``RecordVideo``; ``--policy-map`` draws a tabular run's greedy action and value of
every cell of a grid env into ``policy_map.png``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

from pba_bench import build, console, files
from pba_bench.errors import ConfigError, DamagedRunError, EvalError
from pba_bench.trainers import evaluation, saved
from pba_bench.trainers.run import Run

VIDEOS = "videos"
POLICY_MAP = "policy_map.png"
MAX_FRAME_WIDTH = 400  # wider frames are halved: a 999-step episode at 600x400 is ~720 MB of frames


def run_dirs(paths: list[Path]) -> list[Path]:
    """The run directories at or below ``paths`` (a folder with ``config.yaml`` and ``summary.json``)."""
    found = []
    for path in paths:
        if (path / files.CONFIG).is_file():
            found.append(path)
            continue
        found += sorted(p.parent for p in path.rglob(files.CONFIG)
                        if (p.parent / files.SUMMARY).is_file() and ".hydra" not in p.parts)
    return found


def load_run(run_dir: Path, snapshot: int | None = None):
    """(the run's ``Run`` from its recorded config, a ``RunResult`` holding its saved policy);
    ``EvalError`` naming what is missing."""
    try:
        cfg, record = build.read_recorded(run_dir / files.CONFIG)
        run = build.make_run(cfg)
    except (ConfigError, DamagedRunError) as exc:
        raise EvalError(f"{run_dir}: {exc}") from None
    if run.task != "train":
        raise EvalError(f"{run_dir}: a task={run.task} run trains no policy")
    if run.algo_spec.greedy is None:
        raise EvalError(f"{run_dir}: algo={run.algo.name} saves no policy pba-bench can load")
    if not saved.exists(run_dir, snapshot):
        if snapshot is not None:
            raise EvalError(f"{run_dir}: no snapshot {snapshot} ({saved.SNAPSHOTS}/{snapshot}/); train the run again "
                            f"with save_every=K, K a divisor of {snapshot} below the run's episodes")
        raise EvalError(f"{run_dir}: no saved policy ({saved.POLICY} or {', '.join(saved.OWN_FILES)}); train the run "
                        "again with save_policy=true")
    try:
        # a run recorded with module fingerprints saved its policy with a marker; older ones did not
        owner = record.get("config_sha256") if "modules" in record else None
        return run, saved.as_result(saved.load(run_dir, snapshot, owner))
    except DamagedRunError as exc:
        raise EvalError(str(exc)) from None


def policy_of(run: Run, result, sample: bool, seed: int):
    """(act, for_env): the greedy policy, or the sampled one drawing from ``default_rng([seed, 4])``."""
    if not sample:
        return run.algo_spec.greedy_policy(run, result)
    policy = run.algo_spec.sampled_policy(run, result, np.random.default_rng([seed, 4]))
    if policy is None:
        raise EvalError(f"algo={run.algo.name} has no sampled policy; drop --sample")
    return policy


def csv_name(episodes: int, sample: bool, snapshot: int | None) -> str:
    """``eval_<N>[_sample][_snapshot<K>].csv``."""
    return f"eval_{episodes}{'_sample' if sample else ''}{f'_snapshot{snapshot}' if snapshot is not None else ''}.csv"


def play(run: Run, act, for_env, seed: int, episodes: int) -> dict[str, np.ndarray]:
    """``episodes`` episodes on the run's evaluation seeds for ``seed``: per-episode columns."""
    out = evaluation.run_episodes(run.env, act, seed, episodes, for_env, run.env_spec)
    return {"episode": np.arange(1, episodes + 1), "seed": np.array(evaluation.seeds(seed, episodes), np.int64),
            "return": out["return"], "length": out["length"], "terminated": out["terminated"]}


class Halved(gym.Wrapper):
    """A render env whose frames wider than ``MAX_FRAME_WIDTH`` are halved in each direction."""

    def render(self):
        frame = self.env.render()
        return frame[::2, ::2] if frame is not None and frame.shape[1] > MAX_FRAME_WIDTH else frame


def film(run: Run, act, for_env, run_dir: Path, seed: int, episodes: int, prefix: str) -> list[Path]:
    """Record ``episodes`` episodes (the first evaluation seeds) into ``run_dir/videos/`` as mp4."""
    from gymnasium.wrappers import RecordVideo

    folder = Path(run_dir) / VIDEOS
    env = RecordVideo(Halved(run.env_spec.make(run.env, render_mode="rgb_array")), str(folder),
                      episode_trigger=lambda _: True, name_prefix=prefix, disable_logger=True)
    try:
        for episode_seed in evaluation.seeds(seed, episodes):
            obs, _ = env.reset(seed=episode_seed)
            while True:
                action = act(np.asarray(obs)[None])[0]
                obs, _, terminated, truncated, _ = env.step(for_env(action))
                if terminated or truncated:
                    break
    finally:
        env.close()
    return sorted(folder.glob(f"{prefix}-episode-*.mp4"))


def policy_map(run: Run, result, run_dir: Path) -> Path:
    """Draw a tabular run's greedy policy and values on its grid into ``policy_map.png``."""
    from pba_bench.report import policy_map as drawing

    if run.env_spec.grid is None:
        from pba_bench.envs import registry
        raise EvalError(f"{run_dir}: --policy-map needs a grid env "
                        f"({', '.join(n for n, s in registry.ENVS.items() if s.grid)}); this is {run.env.name}")
    values = run.algo_spec.state_values(run, result)
    if values is None:
        raise EvalError(f"{run_dir}: --policy-map needs a tabular learner; algo={run.algo.name} is not one")
    act, _ = run.algo_spec.greedy_policy(run, result)
    actions = act(np.arange(len(values)))
    title = f"{run.algo.name}, scheme={run.scheme.name}, seed {run.seed}: greedy action and value per cell"
    path = Path(run_dir) / POLICY_MAP
    files.write_atomic(path, drawing.draw(run.env_spec.grid(run.env), actions, values, title))
    return path


def evaluate(run_dir: Path, episodes: int, sample: bool = False, seed: int | None = None, video: bool = False,
             video_episodes: int = 1, draw_map: bool = False, snapshot: int | None = None) -> dict:
    """Evaluate one run directory (see the module docstring); what was measured and written."""
    from pba_bench.report.stats import bootstrap_mean_ci, wilson_interval

    run, result = load_run(run_dir, snapshot)
    seed = run.seed if seed is None else seed
    act, for_env = policy_of(run, result, sample, seed)
    table = play(run, act, for_env, seed, episodes)
    csv = Path(run_dir) / csv_name(episodes, sample, snapshot)
    files.write_atomic(csv, files.table_csv_text(table))
    wins = int(table["terminated"].sum())
    out = {"run_dir": str(run_dir), "episodes": episodes, "return_mean": float(table["return"].mean()),
           "return_ci": bootstrap_mean_ci(table["return"]), "success": wins / episodes,
           "success_ci": wilson_interval(wins, episodes), "csv": csv, "videos": [], "policy_map": None,
           "termination_is_success": run.env_spec.termination_is_success}
    if video:
        act, for_env = policy_of(run, result, sample, seed)  # a fresh generator: the video's own draws
        out["videos"] = film(run, act, for_env, run_dir, seed, min(video_episodes, episodes), csv.stem)
    if draw_map:
        out["policy_map"] = policy_map(run, result, run_dir)
    return out


def one_line(out: dict) -> str:
    """What ``evaluate`` measured, for the terminal."""
    lo, hi = out["return_ci"]
    slo, shi = out["success_ci"]
    ended = "success" if out["termination_is_success"] else "terminated"
    ci = f" (95% CI {lo:.2f} to {hi:.2f})" if np.isfinite(lo) else ""
    text = (f"{out['run_dir']}: {out['episodes']} episodes: return {out['return_mean']:.2f}{ci}, "
            f"{ended} {out['success']:.0%} (95% CI {slo:.0%} to {shi:.0%}) -> {out['csv'].name}")
    for path in out["videos"]:
        text += f"\n  video: {path}"
    if out["policy_map"]:
        text += f"\n  policy map: {out['policy_map']}"
    return text


def main(argv: list[str] | None = None) -> None:
    """The ``pba-bench-eval`` command."""
    parser = argparse.ArgumentParser(prog="pba-bench-eval", description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="+", type=Path,
                        help="run directories, or folders of runs (searched recursively)")
    parser.add_argument("--episodes", type=int, default=10, help="episodes to play per run (default 10)")
    parser.add_argument("--sample", action="store_true", help="sample the trained policy instead of acting greedily")
    parser.add_argument("--seed", type=int, help="the evaluation seeds' stream (default: the run's seed)")
    parser.add_argument("--video", action="store_true", help=f"film episodes into <run>/{VIDEOS}/*.mp4")
    parser.add_argument("--video-episodes", type=int, default=1, help="episodes to film (default 1)")
    parser.add_argument("--policy-map", action="store_true",
                        help=f"draw a tabular run's policy into <run>/{POLICY_MAP}")
    parser.add_argument("--snapshot", type=int,
                        help="evaluate the snapshot taken after this many episodes (save_every)")
    args = parser.parse_args(argv)
    for key in ("episodes", "video_episodes"):
        if getattr(args, key) < 1:
            parser.error(f"--{key.replace('_', '-')}={getattr(args, key)} is not allowed: an integer >= 1")
    if args.seed is not None and args.seed < 0:
        parser.error(f"--seed={args.seed} is not allowed: an integer >= 0")
    if args.video:
        import importlib.util

        if importlib.util.find_spec("moviepy") is None:
            parser.error("--video needs moviepy (and pygame for the classic tasks): pip install -e \".[inspect]\"")
    console.use_working_folder_modules()
    with console.commands("pba-bench-eval"):
        _evaluate_all(parser, args)


def _evaluate_all(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    dirs = run_dirs(args.paths)
    if not dirs:
        parser.error(f"no runs (folders with {files.CONFIG} and {files.SUMMARY}) at or below "
                     f"{', '.join(map(str, args.paths))}")
    failed = 0
    for run_dir in dirs:
        try:
            print(one_line(evaluate(run_dir, args.episodes, args.sample, args.seed, args.video, args.video_episodes,
                                    args.policy_map, args.snapshot)), flush=True)
        except EvalError as exc:
            failed += 1
            print(f"pba-bench-eval: {exc}", file=sys.stderr)
    if failed:
        sys.exit(2)
