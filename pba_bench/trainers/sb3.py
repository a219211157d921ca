"""Stable-Baselines3's A2C and PPO on the shaping wrappers (``algo=sb3_a2c|sb3_ppo``, extra ``sb3``).

The question this answers: does the paper's result hold for a standard library's learner, not
only for this repo's AC-PBA? The env is the Gymnasium env as is (``gymnasium.make``), wrapped by
``PotentialShaping`` (``scheme=pbrs``) or ``LookBackAdvice`` (``scheme=back``) with the scheme's
potential and the algo's gamma; look-ahead PBA needs the learner's cooperation and is not offered
(see ``pba_bench.wrappers``). Training stops when the ``episodes``-th episode ends; the curve has
the same columns as the env's own trainer, so the report treats these runs like any other.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

from pba_bench import potentials
from pba_bench.config import SB3_CLASSES, Sb3Config
from pba_bench.envs import registry
from pba_bench.trainers import evaluation as evaluation_
from pba_bench.trainers.result import CURVE_COLUMNS, RunResult, curve_arrays, empty_curve
from pba_bench.wrappers import LookBackAdvice, PotentialShaping

class EpisodeRecorder(gym.Wrapper):
    """Outermost wrapper: one curve row per finished episode (env return from ``info["env_reward"]``),
    with the env's own columns from its ``episode_stats``."""

    def __init__(self, env: gym.Env, stats_class: type):
        super().__init__(env)
        self.stats = stats_class(1)
        self.curve = empty_curve(CURVE_COLUMNS + stats_class.columns)
        self._ep = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._ep = {"ret": 0.0, "shaped": 0.0, "t": 0}
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        ep = self._ep
        ep["ret"] += info.get("env_reward", reward)
        ep["shaped"] += reward
        ep["t"] += 1
        self.stats.step(np.asarray(obs)[None], np.asarray(action)[None], np.ones(1, dtype=bool))
        if terminated or truncated:
            row = (ep["ret"], ep["shaped"], ep["t"], bool(terminated), *self.stats.end(0, ep["t"]))
            for column, value in zip(self.curve, row):
                self.curve[column].append(value)
        return obs, reward, terminated, truncated, info

    @property
    def episodes(self) -> int:
        return len(self.curve["length"])


def make_env(env_cfg, scheme: potentials.Scheme, gamma: float) -> EpisodeRecorder:
    """The Gymnasium env of ``env_cfg`` (its spec's ``make``), shaped by ``scheme`` (none | pbrs | back), recorded."""
    env_spec = registry.spec(env_cfg.name)
    env = env_spec.make(env_cfg)
    if scheme.name == "pbrs":
        env = PotentialShaping(env, scheme.potential, gamma)
    elif scheme.name == "back":
        env = LookBackAdvice(env, scheme.potential, gamma)
    elif scheme.name != "none":
        raise ValueError(f"scheme={scheme.name}: Stable-Baselines3 runs take none, pbrs or back")
    return EpisodeRecorder(env, env_spec.episode_stats)


def train(env, scheme: potentials.Scheme | str, algo: Sb3Config, seed: int, episodes: int,
          on_progress: Callable[[int], None] | None = None, evaluation: evaluation_.Plan | None = None) -> RunResult:
    """Train SB3 A2C/PPO (``algo.name``) until ``episodes`` episodes have ended; one curve row each.

    ``algo.hyperparams`` go to the SB3 constructor (its defaults otherwise); ``algo.gamma`` is both
    the learner's discount and the wrappers'. Deterministic for a seed on one machine (CPU).
    ``evaluation``: after each due episode, ``model.predict(obs, deterministic=True)`` on the
    evaluation envs (unshaped; the model as it is then, between its own updates).
    """
    import stable_baselines3
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    scheme = potentials.as_scheme(scheme, env)
    recorder = make_env(env, scheme, algo.gamma)
    tenth = max(1, episodes // 10)
    recorder_eval = evaluation_.Recorder(evaluation, episodes, seed)

    class StopAfterEpisodes(BaseCallback):
        def __init__(self):
            super().__init__()
            self.reported = 0
            self.evaluated = 0

        def _on_step(self) -> bool:
            done = recorder.episodes
            if done > self.evaluated and recorder_eval.due(done):
                self.evaluated = done
                recorder_eval.record(env, done, int(sum(recorder.curve["length"])),
                                     lambda obs: self.model.predict(obs, deterministic=True)[0])
            if on_progress is not None and done // tenth > self.reported // tenth:
                self.reported = done
                on_progress(done)
            return done < episodes

    cls = getattr(stable_baselines3, SB3_CLASSES[algo.name])
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # 64-unit MLPs: more threads only contend (and slow parallel sweeps)
    try:
        model = cls(algo.policy, recorder, gamma=algo.gamma, seed=seed, device="cpu", **dict(algo.hyperparams))
        model.learn(total_timesteps=episodes * recorder.spec.max_episode_steps + 1, callback=StopAfterEpisodes())
    finally:
        torch.set_num_threads(threads)
    curve = curve_arrays(recorder.curve)
    return RunResult(curve=curve, env_steps=int(curve["length"].sum()), evaluation=recorder_eval.table())
