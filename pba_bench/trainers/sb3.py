"""Stable-Baselines3's A2C, PPO and DQN on the shaping wrappers (``algo=sb3_a2c|sb3_ppo|sb3_dqn``, extra ``sb3``).

The question this answers: does the paper's result hold for a standard library's learner, not
only for this repo's AC-PBA? The env is the Gymnasium env as is (``gymnasium.make``), wrapped by
``PotentialShaping`` (``scheme=pbrs``) or ``LookBackAdvice`` (``scheme=back``) with the scheme's
potential and the algo's gamma; look-ahead PBA needs the learner's cooperation: DQN gets it by biased
action selection (``pba_bench.trainers.sb3_advice``), A2C and PPO do not offer it (see
``pba_bench.wrappers``). Training stops when the ``episodes``-th episode ends; the curve has
the same columns as the env's own trainer, so the report treats these runs like any other.
"""

from __future__ import annotations

import io
import sys
from collections.abc import Callable

import numpy as np

from pba_bench import potentials, schemes, zoo
from pba_bench.config import Sb3Config
from pba_bench.trainers import saved
from pba_bench.trainers import evaluation as evaluation_
from pba_bench.trainers import run as run_
from pba_bench.trainers.episodes import Progress, make_recorded_env
from pba_bench.trainers.registry import SB3_ADVISED, SB3_CLASSES, load
from pba_bench.trainers.result import RunResult, curve_arrays

NORMALIZATION = "vecnormalize.npz"  # a saved policy's VecNormalize statistics (algo.normalize)


def train(env, scheme: potentials.Scheme | str, algo: Sb3Config, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, evaluation: evaluation_.Plan | None = None) -> RunResult:
    """``train_run`` of a ``Run`` made from these objects."""
    return train_run(run_.of(env, scheme, algo, seed, episodes, evaluation), on_progress)


def _vec_env(run: run_.Run, recorders: list):
    """The VecEnv SB3 trains on: the recorded envs (each shaped by its own wrapper, so autoreset
    restarts each one's shaping at its own episode boundaries) in a ``DummyVecEnv`` under SB3's
    ``Monitor``, as SB3 wraps a single env itself and the Zoo's ``make_vec_env`` does; under
    ``VecNormalize`` when ``algo.normalize`` (which then scales the shaped reward the learner sees,
    as it would a reward the env itself shaped)."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    vec = DummyVecEnv([lambda e=Monitor(r): e for r in recorders])
    normalize = run.algo.normalize
    if normalize is False:
        return vec
    kwargs = {"gamma": run.algo.gamma, **(normalize if isinstance(normalize, dict) else {})}
    return VecNormalize(vec, **kwargs)


def merged_curve(recorders: list) -> tuple[dict[str, list], list[tuple[int, int]], list[int]]:
    """The episodes of n envs stepped together, as one curve in the order they ended (ties by env
    index), the order as (recorder, episode) positions, and the VecEnv step at which each ended.
    Env i's k-th episode ended at the VecEnv step that is the sum of its first k lengths: every env
    steps once per VecEnv step."""
    ends = []
    for i, r in enumerate(recorders):
        ends.extend((int(t), i, k) for k, t in enumerate(np.cumsum(r.curve["length"], dtype=np.int64)))
    ends.sort()
    columns = recorders[0].curve.keys()
    curve = {c: [recorders[i].curve[c][k] for _, i, k in ends] for c in columns}
    return curve, [(i, k) for _, i, k in ends], [t for t, _, _ in ends]


def train_run(run: run_.Run, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """Train SB3 A2C/PPO/DQN (``algo.name``) on ``algo.n_envs`` envs until ``run.episodes`` episodes
    have ended, or for ``run.max_env_steps`` env steps summed over the envs; one curve row per
    finished episode, in the order they ended.

    ``algo.hyperparams`` go to the SB3 constructor (its defaults otherwise; ``lin_`` schedules and
    ``policy_kwargs`` strings as the Zoo writes them: ``zoo.constructor_kwargs``); ``algo.gamma`` is
    both the learner's discount and the wrappers'. Deterministic for a seed on one machine (CPU).
    ``evaluation``: after each due episode, ``model.predict(obs, deterministic=True)`` on the
    evaluation envs (unshaped; the model as it is then, between its own updates). Under a step
    budget a final evaluation always runs after training (``eval_episodes`` deterministic episodes
    on separate unshaped envs, VecNormalize's observation statistics frozen), as the Zoo evaluates.
    """
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import HumanOutputFormat, Logger

    env, algo, seed, episodes, budget = run.env, run.algo, run.seed, run.episodes, run.max_env_steps
    recorders = [make_recorded_env(env, run.env_spec, run.scheme, algo.gamma) for _ in range(algo.n_envs)]
    vec = _vec_env(run, recorders)
    normalized = vec if algo.normalize is not False else None
    progress = Progress(episodes if budget is None else budget, on_progress)
    recorder_eval = evaluation_.Recorder(run)

    def finished() -> int:
        return sum(r.episodes for r in recorders)

    def act(model):
        if normalized is None:
            return lambda obs: model.predict(obs, deterministic=True)[0]
        return lambda obs: model.predict(normalized.normalize_obs(obs), deterministic=True)[0]  # reads, never updates

    exploration: list[float] = []  # DQN's epsilon when each episode ended (its schedule's value)

    class StopAtBudget(BaseCallback):
        def __init__(self):
            super().__init__()
            self.evaluated = 0

        def _on_step(self) -> bool:
            done = finished()
            if hasattr(self.model, "exploration_rate"):
                exploration.extend([float(self.model.exploration_rate)] * (done - len(exploration)))
            if done > self.evaluated and recorder_eval.due(done):
                self.evaluated = done
                recorder_eval.record(done, int(self.num_timesteps), act(self.model),
                                     policy=lambda: model_files(self.model, normalized))
            if run.evaluation.steps_due(self.num_timesteps - vec.num_envs, self.num_timesteps) and \
                    (budget is None or self.num_timesteps < budget):  # the budget's last step: the final point
                recorder_eval.point(done, int(self.num_timesteps), act(self.model))
            if budget is not None:
                progress.update(min(self.num_timesteps, budget))
                return self.num_timesteps < budget
            progress.update(done)
            return done < episodes

    cls = model_class(run)
    advice = {"potential": run.scheme.potential} if schemes.by_learner(run.scheme.name) else {}
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # 64-unit MLPs: more threads only contend (and slow parallel sweeps)
    try:
        model = cls(algo.policy, vec, gamma=algo.gamma, seed=seed, device="cpu", **advice,
                    **zoo.constructor_kwargs(dict(algo.hyperparams)))
        # SB3's default logger makes an empty /tmp/SB3-<time> folder at every learn(); this one writes
        # only what that one shows (its stdout table with verbose >= 1), and no folder
        model.set_logger(Logger(None, [HumanOutputFormat(sys.stdout)] if model.verbose >= 1 else []))
        total = budget if budget is not None else episodes * recorders[0].spec.max_episode_steps * algo.n_envs + 1
        model.learn(total_timesteps=total, callback=StopAtBudget())
        if budget is not None:
            recorder_eval.point(finished(), int(model.num_timesteps), act(model))  # the final evaluation
    finally:
        torch.set_num_threads(threads)
    curve_lists, order, vec_steps = merged_curve(recorders)
    kept = len(order) if budget is not None else episodes
    curve = curve_arrays({c: v[:kept] for c, v in curve_lists.items()})
    diagnostics = {"shaping_abs": np.array([recorders[i].shaping_abs[k] for i, k in order[:kept]])}
    if exploration:
        diagnostics["exploration"] = np.array(exploration[:kept])
    if not run.evaluation.diagnostics:
        diagnostics = None
    env_steps = int(model.num_timesteps) if budget is not None else int(curve["length"].sum())
    # Several envs: an episode's end counts the other envs' steps too, which its curve row cannot tell.
    end_steps = np.asarray(vec_steps[:kept], np.int64) * algo.n_envs if algo.n_envs > 1 else None
    return RunResult(curve=curve, env_steps=env_steps, evaluation=recorder_eval.table(), episode_end_steps=end_steps,
                     diagnostics=diagnostics, saved=model_files(model, normalized), snapshots=recorder_eval.snapshots)


def model_files(model, normalized=None) -> dict[str, bytes]:
    """A model's saved policy: SB3's own ``model.zip`` (``model.save``), as bytes, and under
    ``algo.normalize`` VecNormalize's observation statistics (``vecnormalize.npz``: what the
    policy's inputs are scaled by)."""
    buf = io.BytesIO()
    model.save(buf)
    out = {"model.zip": buf.getvalue()}
    if normalized is not None:
        rms = normalized.obs_rms
        out[NORMALIZATION] = saved.npz_bytes({"mean": rms.mean, "var": rms.var, "norm_obs": normalized.norm_obs,
                                              "clip_obs": normalized.clip_obs, "epsilon": normalized.epsilon})
    return out


def observation_scaler(files_: dict[str, bytes]) -> Callable[[np.ndarray], np.ndarray]:
    """What a saved policy's observations go through: VecNormalize's frozen statistics (its
    ``normalize_obs``: clip((obs - mean) / sqrt(var + epsilon), -clip_obs, clip_obs)), or the identity."""
    if NORMALIZATION not in files_:
        return lambda obs: obs
    with np.load(io.BytesIO(files_[NORMALIZATION])) as z:
        stats = {k: z[k] for k in z.files}
    if not bool(stats["norm_obs"]):
        return lambda obs: obs
    mean, scale, clip = stats["mean"], np.sqrt(stats["var"] + stats["epsilon"]), float(stats["clip_obs"])
    return lambda obs: np.clip((obs - mean) / scale, -clip, clip).astype(np.float32)


def model_class(run: run_.Run) -> type:
    """The SB3 class a run trains: ``algo.name``'s, or its advised class under a scheme the learner
    applies (``scheme=ahead``: biased action selection, ``registry.SB3_ADVISED``)."""
    import stable_baselines3

    if schemes.by_learner(run.scheme.name):
        return load(SB3_ADVISED[run.algo.name])
    return getattr(stable_baselines3, SB3_CLASSES[run.algo.name])


def load_model(run: run_.Run, result):
    """The SB3 model of a run's saved ``model.zip`` (``result.saved``), on the CPU (its learner's class)."""
    model = model_class(run).load(io.BytesIO(result.saved["model.zip"]), device="cpu")
    if schemes.by_learner(run.scheme.name):  # biased action selection needs the run's potential back (it is not pickled)
        model.potential = model.policy.potential = run.scheme.potential
    return model


def greedy(run: run_.Run, result: RunResult) -> tuple[Callable, Callable]:
    """The deterministic policy of a saved model (``model.predict(obs, deterministic=True)``) and
    the identity for the env's actions."""
    model, scale = load_model(run, result), observation_scaler(result.saved)
    return (lambda obs: model.predict(scale(obs), deterministic=True)[0]), (lambda a: a)


def sampler(run: run_.Run, result: RunResult, rng: np.random.Generator) -> tuple[Callable, Callable]:
    """The stochastic policy of a saved model (``deterministic=False``; SB3 samples with torch's
    generator, seeded here from ``rng``)."""
    import torch

    model, scale = load_model(run, result), observation_scaler(result.saved)
    torch.manual_seed(int(rng.integers(2**31)))
    return (lambda obs: model.predict(scale(obs), deterministic=False)[0]), (lambda a: a)
