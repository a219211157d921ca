"""How often each convergence rule says "converged" for a policy that is optimal, and for poor ones,
on a stochastic env: slippery FrozenLake-v1 (4x4, gymnasium's time limit of 100 steps, its
registered threshold 0.70; the best success rate within 100 steps is 0.744, exactly).

Each simulated run is a fixed policy played for E episodes (gymnasium's own sampling, replayed by
the compiled tabular model, so the numbers are gymnasium's). A rule that an optimal policy meets
with high probability and a poor one rarely can tell a learner that reached the optimum from one
that did not. Rules:

* ``every trailing-10 >= thr``: the gridworld's rule with the env's threshold (every trailing-10
  mean from n on);
* ``solved once (Gym)``: some trailing-100 mean reaches the threshold;
* ``sustained mean (ours)``: some trailing-100 mean reaches it and so does the mean from that
  window to the end (``pba_bench.envs.gym_env.episodes_to_sustained_mean``, what env=gym uses).

    python scripts/convergence_rule.py   # ~20 s; writes outputs/convergence_rule/table.md
"""

from __future__ import annotations

import sys
from pathlib import Path

import numba
import numpy as np

from pba_bench import exact, metrics
from pba_bench.envs import gym_env, tabular

RUNS = 1000
EPISODES = (200, 500, 1000)
OUT = Path(__file__).resolve().parents[1] / "outputs/convergence_rule"


@numba.njit(cache=True)
def _play(pi, rng, episodes, max_steps, next_state, cum, reward, terminated, n_outcomes, draws, start_cum, draw_start,
          start_state):
    returns = np.zeros(episodes)
    for ep in range(episodes):
        s = tabular.start(rng, start_cum, draw_start, start_state)
        for _ in range(max_steps):
            u, a, c = rng.random(), 0, pi[s, 0]
            while u >= c and a < pi.shape[1] - 1:
                a += 1
                c += pi[s, a]
            s, r, done = tabular.step(s, a, rng, next_state, cum, reward, terminated, n_outcomes, draws)
            returns[ep] += r
            if done:
                break
    return returns


def solved_once(returns: np.ndarray, window: int, threshold: float) -> int | None:
    """Gym's "solved": the first n whose trailing-``window`` mean reaches ``threshold`` (None if none)."""
    hits = np.flatnonzero(np.convolve(returns, np.ones(window) / window, "valid") >= threshold)
    return int(hits[0]) + window if hits.size else None


def optimal_policy(model) -> np.ndarray:
    """The greedy policy of the infinite-horizon optimal values (stationary), as a table."""
    e = tabular.exact_model(model)
    live = np.ones(len(e.R), dtype=bool)
    live[list(e.terminal)] = False
    V = np.zeros(len(e.R))
    for _ in range(10_000):
        V = np.where(live, (e.R + e.P @ V).max(axis=1), 0.0)
    pi = np.zeros_like(e.R)
    pi[np.arange(len(e.R)), (e.R + e.P @ V).argmax(axis=1)] = 1.0
    return pi


def main() -> None:
    cfg = gym_env.GymConfig(id="FrozenLake-v1")
    model = gym_env.tabular_model(cfg)
    threshold, steps = gym_env.reward_threshold(cfg), gym_env.max_episode_steps(cfg)
    e = tabular.exact_model(model)
    best = exact.optimal_return_within(e.P, e.R, e.start, e.terminal, steps)
    opt = optimal_policy(model)
    uniform = np.full_like(opt, 1 / opt.shape[1])
    policies = {"optimal (stationary)": opt, **{f"optimal, {eps:.0%} random actions": (1 - eps) * opt + eps * uniform
                                                  for eps in (0.02, 0.05, 0.2)}, "uniform random": uniform}
    m = model
    rules = {
        "every trailing-10 >= thr": lambda r: metrics.episodes_to_converge_by_return(r, 10, threshold),
        "solved once (Gym)": lambda r: solved_once(r, 100, threshold),
        "sustained mean (ours)": lambda r: gym_env.episodes_to_sustained_mean(r, 100, threshold),
    }
    lines = [f"# Convergence rules on a stochastic env: slippery FrozenLake-v1 (threshold {threshold}, "
             f"{steps} steps)", "", f"From `python {' '.join(['scripts/convergence_rule.py', *sys.argv[1:]])}`: "
             f"{RUNS} simulated runs per cell, each a fixed policy for E episodes. Best success rate within "
             f"{steps} steps: {best:.4f} (finite-horizon DP). Cells: share of runs the rule calls converged.", "",
             "| policy | success rate | E | " + " | ".join(rules) + " |", "|---|---|---|" + "---|" * len(rules)]
    for name, pi in policies.items():
        rng = np.random.default_rng(0)
        rate = _play(pi, rng, 20_000, steps, m.next_state, m.cum, m.reward, m.terminated, m.n_outcomes, m.draws,
                     m.start_cum, m.draw_start, m.start_state).mean()
        for episodes in EPISODES:
            hits = np.zeros(len(rules))
            for run in range(RUNS):
                r = _play(pi, np.random.default_rng([run, episodes]), episodes, steps, m.next_state, m.cum, m.reward,
                          m.terminated, m.n_outcomes, m.draws, m.start_cum, m.draw_start, m.start_state)
                hits += [rule(r) is not None for rule in rules.values()]
            lines.append(f"| {name} | {rate:.3f} | {episodes} | " + " | ".join(f"{100 * h / RUNS:.1f} %" for h in hits)
                         + " |")
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
