"""A user's own env and its potentials: pba-bench env=gym env.id=pba_bench.examples.corridor:Corridor-v0.

Cells 0..n-1 from 0 to the goal n-1; action 0 left, 1 right; a move slips w.p. ``slip``; -1 per step."""
import gymnasium as gym


class Corridor(gym.Env):
    def __init__(self, n: int = 8, slip: float = 0.1):
        self.n, self.slip = n, slip
        self.observation_space, self.action_space = gym.spaces.Discrete(n), gym.spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.pos = 0
        return self.pos, {}

    def step(self, action):
        if self.np_random.random() >= self.slip:
            self.pos = min(max(self.pos + (1 if action == 1 else -1), 0), self.n - 1)
        return self.pos, -1.0, self.pos == self.n - 1, False, {}


def closer(obs, info):  # PBRS potential (obs, info): how far along
    return float(obs)


def go_right(obs, action, info):  # PBA potential (obs, action, info): advice to move right
    return float(action == 1)


gym.register("Corridor-v0", entry_point=Corridor, max_episode_steps=50, reward_threshold=-10.0)
