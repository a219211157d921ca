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
from collections.abc import Callable

import numpy as np

from pba_bench import potentials
from pba_bench.config import Sb3Config
from pba_bench.trainers import evaluation as evaluation_
from pba_bench.trainers import run as run_
from pba_bench.trainers.episodes import Progress, make_recorded_env
from pba_bench.trainers.registry import SB3_ADVISED, SB3_CLASSES, load
from pba_bench.trainers.result import RunResult, curve_arrays


def train(env, scheme: potentials.Scheme | str, algo: Sb3Config, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, evaluation: evaluation_.Plan | None = None) -> RunResult:
    """``train_run`` of a ``Run`` made from these objects."""
    return train_run(run_.of(env, scheme, algo, seed, episodes, evaluation), on_progress)


def train_run(run, on_progress: Callable[[int], None] | None = None) -> RunResult:
    """Train SB3 A2C/PPO/DQN (``algo.name``) until ``run.episodes`` episodes have ended; one curve row each.

    ``algo.hyperparams`` go to the SB3 constructor (its defaults otherwise); ``algo.gamma`` is both
    the learner's discount and the wrappers'. Deterministic for a seed on one machine (CPU).
    ``evaluation``: after each due episode, ``model.predict(obs, deterministic=True)`` on the
    evaluation envs (unshaped; the model as it is then, between its own updates).
    """
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    env, algo, seed, episodes = run.env, run.algo, run.seed, run.episodes
    recorder = make_recorded_env(env, run.env_spec, run.scheme, algo.gamma)
    progress = Progress(episodes, on_progress)
    recorder_eval = evaluation_.Recorder(run)

    exploration: list[float] = []  # DQN's epsilon when each episode ended (its schedule's value)

    class StopAfterEpisodes(BaseCallback):
        def __init__(self):
            super().__init__()
            self.evaluated = 0

        def _on_step(self) -> bool:
            done = recorder.episodes
            if hasattr(self.model, "exploration_rate"):
                exploration.extend([float(self.model.exploration_rate)] * (done - len(exploration)))
            if done > self.evaluated and recorder_eval.due(done):
                self.evaluated = done
                recorder_eval.record(done, int(sum(recorder.curve["length"])),
                                     lambda obs: self.model.predict(obs, deterministic=True)[0],
                                     policy=lambda: model_files(self.model))
            progress.update(done)
            return done < episodes

    cls = model_class(run)
    advice = {"potential": run.scheme.potential} if run.scheme.name == "ahead" else {}
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # 64-unit MLPs: more threads only contend (and slow parallel sweeps)
    try:
        model = cls(algo.policy, recorder, gamma=algo.gamma, seed=seed, device="cpu", **advice,
                    **dict(algo.hyperparams))
        model.learn(total_timesteps=episodes * recorder.spec.max_episode_steps + 1, callback=StopAfterEpisodes())
    finally:
        torch.set_num_threads(threads)
    curve = curve_arrays(recorder.curve)
    diagnostics = {"shaping_abs": np.array(recorder.shaping_abs[:episodes])}
    if exploration:
        diagnostics["exploration"] = np.array(exploration[:episodes])
    if not run.evaluation.diagnostics:
        diagnostics = None
    return RunResult(curve=curve, env_steps=int(curve["length"].sum()), evaluation=recorder_eval.table(),
                     diagnostics=diagnostics, saved=model_files(model), snapshots=recorder_eval.snapshots)


def model_files(model) -> dict[str, bytes]:
    """A model's saved policy: SB3's own ``model.zip`` (``model.save``), as bytes."""
    buf = io.BytesIO()
    model.save(buf)
    return {"model.zip": buf.getvalue()}


def model_class(run) -> type:
    """The SB3 class a run trains: ``algo.name``'s, or its advised class under ``scheme=ahead``
    (biased action selection, ``registry.SB3_ADVISED``)."""
    import stable_baselines3

    if run.scheme.name == "ahead":
        return load(SB3_ADVISED[run.algo.name])
    return getattr(stable_baselines3, SB3_CLASSES[run.algo.name])


def load_model(run, result):
    """The SB3 model of a run's saved ``model.zip`` (``result.saved``), on the CPU (its learner's class)."""
    model = model_class(run).load(io.BytesIO(result.saved["model.zip"]), device="cpu")
    if run.scheme.name == "ahead":  # biased action selection needs the run's potential back (it is not pickled)
        model.potential = model.policy.potential = run.scheme.potential
    return model


def greedy(run, result: RunResult) -> tuple[Callable, Callable]:
    """The deterministic policy of a saved model (``model.predict(obs, deterministic=True)``) and
    the identity for the env's actions."""
    model = load_model(run, result)
    return (lambda obs: model.predict(obs, deterministic=True)[0]), (lambda a: a)


def sampler(run, result: RunResult, rng: np.random.Generator) -> tuple[Callable, Callable]:
    """The stochastic policy of a saved model (``deterministic=False``; SB3 samples with torch's
    generator, seeded here from ``rng``)."""
    import torch

    model = load_model(run, result)
    torch.manual_seed(int(rng.integers(2**31)))
    return (lambda obs: model.predict(obs, deterministic=False)[0]), (lambda a: a)
