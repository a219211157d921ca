"""A user's own learner, written against pba-bench's contract (``algo=external``): REINFORCE with a
linear policy (softmax over Discrete actions, a Gaussian of fixed width over Box ones) on the
observation (Box, flattened) or its one-hot (Discrete). Nothing here is pba-bench's but the contract.

    pba-bench -m algo=external algo.train=pba_bench.examples.reinforce:train env=cartpole scheme=none,pbrs,back seed=0-4
"""

import numpy as np


def _features(space, obs):
    if hasattr(space, "n"):
        return np.eye(space.n)[int(obs)]
    return np.append(np.asarray(obs, dtype=float).ravel(), 1.0)  # with a bias


def train(env, *, seed, episodes, gamma, lr=0.01, sigma=0.5):
    """REINFORCE on ``env`` (already shaped for the run); one mapping per episode."""
    rng = np.random.default_rng(seed)
    discrete = hasattr(env.action_space, "n")
    obs, info = env.reset(seed=seed)
    width = len(_features(env.observation_space, obs))
    theta = np.zeros((width, env.action_space.n if discrete else env.action_space.shape[0]))
    out = []
    for _ in range(episodes):
        grads, rewards, env_return, done = [], [], 0.0, False
        while not done:
            x = _features(env.observation_space, obs)
            if discrete:
                logits = x @ theta
                p = np.exp(logits - logits.max())
                p /= p.sum()
                a = int(rng.choice(len(p), p=p))
                grads.append(np.outer(x, np.eye(len(p))[a] - p))  # grad log pi(a|x)
            else:
                mean = x @ theta
                a = mean + sigma * rng.standard_normal(mean.shape)
                grads.append(np.outer(x, (a - mean) / sigma**2))
                a = np.clip(a, env.action_space.low, env.action_space.high)
            obs, reward, terminated, truncated, info = env.step(a)
            rewards.append(reward)  # the shaped reward: what the learner learns from
            env_return += info.get("env_reward", reward)  # the env's own (scheme=none: not wrapped)
            done = terminated or truncated
        ret = 0.0
        for g, r in zip(reversed(grads), reversed(rewards)):  # G_t = r_t + gamma * G_{t+1}
            ret = r + gamma * ret
            theta += lr * ret * g
        out.append({"env_return": env_return, "length": len(rewards), "terminated": terminated,
                    "policy_norm": float(np.linalg.norm(theta))})  # an extra key: a curve column of its own
        obs, info = env.reset()
    return out
