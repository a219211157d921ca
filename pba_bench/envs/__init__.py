"""Environments. Importing this package registers them with gymnasium."""

import gymnasium as gym

if "pba_bench/PuddleJump-v0" not in gym.registry:
    gym.register(id="pba_bench/PuddleJump-v0", entry_point="pba_bench.envs.puddle_jump:PuddleJumpEnv",
                 max_episode_steps=500)
