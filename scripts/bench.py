"""Throughput benchmarks, each against its baseline in the same run. Prints one table.

    python scripts/bench.py            # everything
    python scripts/bench.py --quick    # fewer steps, for a smoke check

Rows: tabular AC-PBA compiled vs its plain Python reference loop (same config, same seed);
compiled soft-Q, against the same plain loop; batched neural AC-PBA on mountain car at N agents
(agent-steps/s) vs the plain single-agent gymnasium loop and vs Stable-Baselines3's A2C on the
same env (``pip install -e ".[bench]"``; the row is skipped without it).
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from pba_bench.config import AcNNConfig, AcTabularConfig, SoftQConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.trainers import ac_nn, ac_tabular, soft_q


def steps_per_second(fn, *args) -> tuple[float, int]:
    tic = time.perf_counter()
    result = fn(*args)
    wall = time.perf_counter() - tic
    return result.env_steps / wall, result.env_steps


def bench_tabular(quick: bool) -> list[tuple[str, float, str, float]]:
    env, algo = PuddleJumpConfig(), AcTabularConfig()
    ac_tabular.train(env, "back", algo, 0, 2)  # compile (or load the numba cache) outside the timing
    fast_episodes, ref_episodes = (300, 10) if quick else (3000, 60)
    rows = []
    for scheme in ("none", "back"):
        fast, _ = steps_per_second(ac_tabular.train, env, scheme, algo, 0, fast_episodes)
        ref, _ = steps_per_second(ac_tabular.train_reference, env, scheme, algo, 0, ref_episodes)
        rows.append((f"tabular AC-PBA ({scheme}), compiled", fast, "plain Python loop", fast / ref))
        rows.append((f"tabular AC-PBA ({scheme}), plain Python loop", ref, "-", 1.0))
    soft_q.train(env, "pbrs", SoftQConfig(), 0, 1)  # compile
    sq, _ = steps_per_second(soft_q.train, env, "pbrs", SoftQConfig(), 0, fast_episodes // 10)
    rows.append(("tabular soft-Q (pbrs), compiled", sq, "plain AC-PBA loop", sq / ref))
    return rows


def sb3_a2c_steps_per_second(steps: int, shaped: bool = False) -> float | None:
    """SB3 A2C's env steps/s on mountain car; ``shaped``: behind the LookBackAdvice wrapper."""
    try:
        from stable_baselines3 import A2C
    except ImportError:
        return None
    import gymnasium as gym

    from pba_bench.paper_potentials import mountain_car_pba
    from pba_bench.wrappers import LookBackAdvice

    env = gym.make("MountainCarContinuous-v0")
    if shaped:
        env = LookBackAdvice(env, mountain_car_pba, gamma=0.99)
    model = A2C("MlpPolicy", env, device="cpu", seed=0)
    model.learn(200)  # warm-up
    tic = time.perf_counter()
    model.learn(total_timesteps=steps)
    return steps / (time.perf_counter() - tic)


def bench_mountain_car(quick: bool) -> list[tuple[str, float, str, float]]:
    env, algo = MountainCarConfig(), AcNNConfig()
    ac_nn.train(env, "back", algo, 0, 1)  # compile the Adam kernel, warm torch up
    plain, _ = steps_per_second(ac_nn.train_reference, env, "back", algo, 0, 1)
    sb3 = sb3_a2c_steps_per_second(1000 if quick else 10000)
    rows = [("mountain car, plain single-agent loop", plain, "-", 1.0)]
    if sb3 is not None:
        rows.append(("mountain car, SB3 A2C (n_steps=5)", sb3, "plain single-agent loop", sb3 / plain))
        shaped = sb3_a2c_steps_per_second(1000 if quick else 10000, shaped=True)
        rows.append(("mountain car, SB3 A2C + LookBackAdvice wrapper", shaped, "SB3 A2C", shaped / sb3))
    for n in (1, 10) if quick else (1, 10, 40, 100):
        members = [ac_nn.Member(("none", "pbrs", "ahead", "back")[i % 4], algo, i) for i in range(n)]
        tic = time.perf_counter()
        results = ac_nn.train_batch(env, members, 1)
        sps = sum(r.env_steps for r in results) / (time.perf_counter() - tic)
        rows.append((f"mountain car, batched N={n}", sps, "plain single-agent loop", sps / plain))
        if sb3 is not None:
            rows.append((f"mountain car, batched N={n}", sps, "SB3 A2C", sps / sb3))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps, for a smoke check")
    args = parser.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()} "
          f"numpy {np.__version__}")
    rows = bench_tabular(args.quick) + bench_mountain_car(args.quick)
    width = max(len(r[0]) for r in rows)
    print(f"{'trainer':<{width}}  {'env steps/s':>12}  ratio vs baseline")
    for name, sps, baseline, ratio in rows:
        print(f"{name:<{width}}  {sps:>12,.0f}  {ratio:>6.1f}x  ({baseline})" if baseline != "-"
              else f"{name:<{width}}  {sps:>12,.0f}       1.0x  (baseline)")


if __name__ == "__main__":
    main()
