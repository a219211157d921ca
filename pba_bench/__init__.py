"""pba-bench: potential-based reward shaping and advice for stochastic policy learning.

Importing the package registers its gymnasium envs, ``pba_bench/PuddleJump-v0`` and Behboudian et
al.'s ``pba_bench/AdviceToy-v0`` and ``pba_bench/AdviceGrid-v0`` (by name only: an env's module
loads when the env is made), so ``import pba_bench`` then ``gymnasium.make("pba_bench/PuddleJump-v0")`` works.
"""

import gymnasium as _gymnasium

__version__ = "0.2.0"

if "pba_bench/PuddleJump-v0" not in _gymnasium.registry:
    _gymnasium.register(id="pba_bench/PuddleJump-v0", entry_point="pba_bench.envs.puddle_jump:PuddleJumpEnv",
                        max_episode_steps=500)

# Behboudian et al. (2020): a 2x2 toy and a 20x20 gridworld (pba_bench.examples.advice_grids).
for _id, _entry, _steps in (("pba_bench/AdviceToy-v0", "pba_bench.examples.advice_grids:AdviceGridEnv", 100),
                            ("pba_bench/AdviceGrid-v0", "pba_bench.examples.advice_grids:grid_20x20", 10_000)):
    if _id not in _gymnasium.registry:
        _gymnasium.register(id=_id, entry_point=_entry, max_episode_steps=_steps)
