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

from collections.abc import Callable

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
    import stable_baselines3
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    env, algo, seed, episodes = run.env, run.algo, run.seed, run.episodes
    recorder = make_recorded_env(env, run.env_spec, run.scheme, algo.gamma)
    progress = Progress(episodes, on_progress)
    recorder_eval = evaluation_.Recorder(run)

    class StopAfterEpisodes(BaseCallback):
        def __init__(self):
            super().__init__()
            self.evaluated = 0

        def _on_step(self) -> bool:
            done = recorder.episodes
            if done > self.evaluated and recorder_eval.due(done):
                self.evaluated = done
                recorder_eval.record(done, int(sum(recorder.curve["length"])),
                                     lambda obs: self.model.predict(obs, deterministic=True)[0])
            progress.update(done)
            return done < episodes

    cls = getattr(stable_baselines3, SB3_CLASSES[algo.name])
    advice = {}
    if run.scheme.name == "ahead":  # biased action selection: the learner's own class (registry.SB3_ADVISED)
        cls = load(SB3_ADVISED[algo.name])
        advice = {"potential": run.scheme.potential}
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # 64-unit MLPs: more threads only contend (and slow parallel sweeps)
    try:
        model = cls(algo.policy, recorder, gamma=algo.gamma, seed=seed, device="cpu", **advice,
                    **dict(algo.hyperparams))
        model.learn(total_timesteps=episodes * recorder.spec.max_episode_steps + 1, callback=StopAfterEpisodes())
    finally:
        torch.set_num_threads(threads)
    curve = curve_arrays(recorder.curve)
    return RunResult(curve=curve, env_steps=int(curve["length"].sum()), evaluation=recorder_eval.table())
