"""Throughput benchmarks, each against its baseline in the same run. Prints one table.

    python scripts/bench.py            # everything
    python scripts/bench.py --quick    # fewer steps, for a smoke check

Rows: tabular AC-PBA compiled vs its plain Python reference loop (same config, same seed);
compiled soft-Q, against the same plain loop.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from pba_bench.config import AcTabularConfig, PuddleJumpConfig, SoftQConfig
from pba_bench.trainers import ac_tabular, soft_q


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps, for a smoke check")
    args = parser.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()} "
          f"numpy {np.__version__}")
    rows = bench_tabular(args.quick)
    width = max(len(r[0]) for r in rows)
    print(f"{'trainer':<{width}}  {'env steps/s':>12}  ratio vs baseline")
    for name, sps, baseline, ratio in rows:
        print(f"{name:<{width}}  {sps:>12,.0f}  {ratio:>6.1f}x  ({baseline})" if baseline != "-"
              else f"{name:<{width}}  {sps:>12,.0f}       1.0x  (baseline)")


if __name__ == "__main__":
    main()
