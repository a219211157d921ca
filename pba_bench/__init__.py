"""pba-bench: potential-based reward shaping and advice for stochastic policy learning.

Importing the package registers its gymnasium env, ``pba_bench/PuddleJump-v0`` (by name only: the
env's module loads when the env is made), so ``import pba_bench`` then
``gymnasium.make("pba_bench/PuddleJump-v0")`` works.
"""

import gymnasium as _gymnasium

__version__ = "0.2.0"

if "pba_bench/PuddleJump-v0" not in _gymnasium.registry:
    _gymnasium.register(id="pba_bench/PuddleJump-v0", entry_point="pba_bench.envs.puddle_jump:PuddleJumpEnv",
                        max_episode_steps=500)
