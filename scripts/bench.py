"""Throughput benchmarks, each against its baseline in the same run. Prints one table.

    python scripts/bench.py            # everything
    python scripts/bench.py --quick    # fewer steps, for a smoke check

Rows: tabular AC-PBA compiled vs its plain Python reference loop (same config, same seed);
compiled soft-Q, against the same plain loop; neural AC-PBA at N agents (agent-steps/s): the fused
trainer vs the torch batched trainer it replaced (``scripts/ac_nn_torch.py``), vs the plain
single-agent gymnasium loop and vs Stable-Baselines3's A2C on mountain car (``pip install -e
".[bench]"``; the SB3 rows are skipped without it), and fused vs torch on CartPole-v1 (a
categorical head, one gymnasium env per agent); fused vs torch at the authors' mountain-car networks
(40-40 / 400-400 ELU, N = 1, 10, 20, 40); what the per-update diagnostics cost (each
compiled loop and the fused trainer with ``diagnostics`` on vs off). Ends with FLOPs and bytes per agent-step and the
fraction of the core's measured float32 GEMM peak the fused trainer reaches, and for the authors'
networks the bytes moved per agent-step beside this machine's memory bandwidth.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from pba_bench.config import AcNNConfig
from pba_bench.trainers.ac_tabular import AcTabularConfig
from pba_bench.trainers.soft_q import SoftQConfig
from pba_bench.trainers.td_control import TdControlConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.envs.gym_env import GymConfig
import ac_nn_torch  # noqa: E402  (beside this script: the torch baseline)
from pba_bench.trainers import ac_nn, ac_tabular, evaluation, soft_q, td_control
from pba_bench.trainers import run as run_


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
    for name in ("q_learning", "sarsa"):  # Q-learning and SARSA with look-back advice, against their own plain loop
        run = run_.of(env, "back", TdControlConfig(name=name), 0, fast_episodes)
        td_control.train_run(run_.of(env, "back", TdControlConfig(name=name), 0, 1))  # compile
        fast, _ = steps_per_second(td_control.train_run, run)
        ref, _ = steps_per_second(td_control.reference_run, run_.of(env, "back", TdControlConfig(name=name), 0,
                                                                     ref_episodes))
        rows.append((f"tabular {name} (back), compiled", fast, "plain Python loop", fast / ref))
        rows.append((f"tabular {name} (back), plain Python loop", ref, "-", 1.0))
    return rows


def best_of_three(fn, *args) -> float:
    """The best env steps/s of three identical calls (results: one RunResult or a list of them)."""
    best = 0.0
    for _ in range(3):
        tic = time.perf_counter()
        result = fn(*args)
        wall = time.perf_counter() - tic
        steps = sum(r.env_steps for r in result) if isinstance(result, list) else result.env_steps
        best = max(best, steps / wall)
    return best


def bench_diagnostics(quick: bool) -> list[tuple[str, float, str, float]]:
    """What the per-update diagnostics cost: each compiled loop and the fused trainer with
    ``diagnostics`` on (the default) against the same run with it off, best of three each."""
    env, episodes = PuddleJumpConfig(), 300 if quick else 3000
    off, on = evaluation.Plan(diagnostics=False), evaluation.Plan()
    cases = {
        "tabular AC-PBA (back)": lambda plan: ac_tabular.train(env, "back", AcTabularConfig(), 0, episodes,
                                                               evaluation=plan),
        "tabular soft-Q (pbrs)": lambda plan: soft_q.train(env, "pbrs", SoftQConfig(), 0, episodes // 10,
                                                           evaluation=plan),
        **{f"tabular {name} (back)": (lambda plan, name=name: td_control.train_run(
            run_.of(env, "back", TdControlConfig(name=name), 0, episodes, plan))) for name in ("q_learning", "sarsa")},
        "mountain car, fused N=10": lambda plan: ac_nn.train_batch(
            MountainCarConfig(), [ac_nn.Member("back", AcNNConfig(), s) for s in range(10)], 1 if quick else 3,
            evaluation=plan),
    }
    rows = []
    for name, train in cases.items():
        train(off)  # compile
        without, with_ = best_of_three(train, off), best_of_three(train, on)
        rows.append((f"{name}, diagnostics=false", without, "-", 1.0))
        rows.append((f"{name}, diagnostics on", with_, "diagnostics=false", with_ / without))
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


CARTPOLE = GymConfig(id="CartPole-v1", state_potential="pba_bench.suite.cartpole:upright",
                     action_potential="pba_bench.suite.cartpole:push_under_the_lean")


def bench_sb3_vec(quick: bool) -> list[tuple[str, float, str, float]]:
    """SB3 A2C and PPO with the RL Zoo's CartPole-v1 hyperparameters (``algo.preset=zoo``) at
    ``n_envs`` = 1, 8, 16 (the rest of the entry unchanged), scheme=back, env steps/s, each against
    n_envs = 1: what the Zoo comparison's ~20 M env steps cost (issue 29)."""
    import dataclasses

    from pba_bench import zoo
    from pba_bench.config import Sb3Config
    from pba_bench.trainers import sb3

    if not zoo.installed():
        return []
    rows = []
    steps = 4_096 if quick else 32_768
    for name in ("sb3_a2c", "sb3_ppo"):
        entry = zoo.preset(name, "CartPole-v1")
        base = None
        for n_envs in (1, 8, 16):
            algo = Sb3Config(name=name, gamma=entry.gamma or 0.99, n_envs=n_envs, hyperparams=dict(entry.hyperparams))
            run = dataclasses.replace(run_.of(CARTPOLE, "back", algo, 0, 1), max_env_steps=steps)
            tic = time.perf_counter()
            sb3.train_run(run)
            sps = steps / (time.perf_counter() - tic)
            label = f"CartPole {name} zoo, n_envs={n_envs}"
            if base is None:
                base = sps
                rows.append((label, sps, "-", 1.0))
            else:
                rows.append((label, sps, f"{name} n_envs=1", sps / base))
    return rows


REPEATS = 3  # best of: this machine's speed wanders by +-20 % from one second to the next


def _lockstep(train_batch, env, algo, n: int, episodes: int = 1) -> float:
    """Agent-steps/s of a ``train_batch`` call with n members (the four schemes in turn), best of
    ``REPEATS`` (the runs are identical, so the fastest is the least disturbed)."""
    members = [ac_nn.Member(("none", "pbrs", "ahead", "back")[i % 4], algo, i) for i in range(n)]
    best = 0.0
    for _ in range(REPEATS):
        tic = time.perf_counter()
        results = train_batch(env, members, episodes)
        best = max(best, sum(r.env_steps for r in results) / (time.perf_counter() - tic))
    return best


def bench_neural(quick: bool) -> list[tuple[str, float, str, float]]:
    """The fused trainer vs the torch batched trainer it replaced (``ac_nn_torch``, same run) vs
    the plain single-agent loop vs SB3 A2C, on mountain car; fused vs torch on CartPole too."""
    env, algo = MountainCarConfig(), AcNNConfig()
    for train_batch in (ac_nn.train_batch, ac_nn_torch.train_batch):  # compile / warm up outside the timing
        train_batch(env, [ac_nn.Member("back", algo, 0), ac_nn.Member("ahead", algo, 1)], 1)
    plain, _ = steps_per_second(ac_nn.train_reference, env, "back", algo, 0, 1)
    sb3 = sb3_a2c_steps_per_second(1000 if quick else 10000)
    rows = [("mountain car, plain single-agent loop", plain, "-", 1.0)]
    if sb3 is not None:
        rows.append(("mountain car, SB3 A2C (n_steps=5)", sb3, "plain single-agent loop", sb3 / plain))
        shaped = sb3_a2c_steps_per_second(1000 if quick else 10000, shaped=True)
        rows.append(("mountain car, SB3 A2C + LookBackAdvice wrapper", shaped, "SB3 A2C", shaped / sb3))
    for n in (1, 10) if quick else (1, 10, 40, 100):
        torch_sps = _lockstep(ac_nn_torch.train_batch, env, algo, n)
        fused_sps = _lockstep(ac_nn.train_batch, env, algo, n)
        rows.append((f"mountain car, torch batched N={n}", torch_sps, "plain single-agent loop", torch_sps / plain))
        rows.append((f"mountain car, fused N={n}", fused_sps, "torch batched, same N", fused_sps / torch_sps))
        rows.append((f"mountain car, fused N={n}", fused_sps, "plain single-agent loop", fused_sps / plain))
        if sb3 is not None:
            rows.append((f"mountain car, fused N={n}", fused_sps, "SB3 A2C", fused_sps / sb3))
    cart_algo = AcNNConfig(lr_actor=1e-3, lr_critic=1e-3)
    pot = {"state": "pba_bench.examples.cartpole:upright", "action": "pba_bench.examples.cartpole:push_under_the_lean"}
    cartpole = GymConfig(id="CartPole-v1", state_potential=pot["state"], action_potential=pot["action"])
    for train_batch in (ac_nn.train_batch, ac_nn_torch.train_batch):
        train_batch(cartpole, [ac_nn.Member("back", cart_algo, 0)], 1)
    for n in (1, 10) if quick else (10, 40):
        torch_sps = _lockstep(ac_nn_torch.train_batch, cartpole, cart_algo, n, 5)
        fused_sps = _lockstep(ac_nn.train_batch, cartpole, cart_algo, n, 5)
        rows.append((f"CartPole-v1 (categorical), torch batched N={n}", torch_sps, "-", 1.0))
        rows.append((f"CartPole-v1 (categorical), fused N={n}", fused_sps, "torch batched, same N",
                     fused_sps / torch_sps))
    return rows


AUTHORS_NETS = AcNNConfig(actor_hidden=(40, 40), critic_hidden=(400, 400), activation="elu", init="glorot_zero_bias")


def bench_authors_width(quick: bool) -> list[tuple[str, float, str, float]]:
    """The fused trainer vs the torch batched trainer at the authors' mountain-car networks (a 40-40
    ELU actor, a 400-400 ELU critic: 163,843 parameters per agent), same run."""
    env = MountainCarConfig()
    for train_batch in (ac_nn.train_batch, ac_nn_torch.train_batch):
        train_batch(MountainCarConfig(max_episode_steps=20), [ac_nn.Member("back", AUTHORS_NETS, 0)], 1)
    rows = []
    for n in (1, 10) if quick else (1, 10, 20, 40):
        torch_sps = _lockstep(ac_nn_torch.train_batch, env, AUTHORS_NETS, n)
        fused_sps = _lockstep(ac_nn.train_batch, env, AUTHORS_NETS, n)
        rows.append((f"mountain car, authors' nets, torch batched N={n}", torch_sps, "-", 1.0))
        rows.append((f"mountain car, authors' nets, fused N={n}", fused_sps, "torch batched, same N", fused_sps / torch_sps))
    return rows


def memory_bandwidth() -> float:
    """This machine's memory bandwidth, GB/s: the best of five copies of a 256 MB array (read + write)."""
    a, b = np.ones(2 ** 25), np.empty(2 ** 25)
    best = 0.0
    for _ in range(5):
        tic = time.perf_counter()
        np.copyto(b, a)
        best = max(best, 2 * a.nbytes / (time.perf_counter() - tic) / 1e9)
    return best


def peak_gflops() -> float:
    """One core's float32 GEMM rate (torch, one thread, 1024 x 1024): the practical peak."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        a, b = torch.randn(1024, 1024), torch.randn(1024, 1024)
        torch.mm(a, b)
        tic, reps = time.perf_counter(), 20
        for _ in range(reps):
            torch.mm(a, b)
        return 2 * 1024 ** 3 * reps / (time.perf_counter() - tic) / 1e9
    finally:
        torch.set_num_threads(threads)


def work_per_agent_step(hidden=(64, 64), obs=2, head=2, critic_hidden=None) -> tuple[float, float]:
    """(FLOPs, bytes) of one fused mountain-car agent-step, counted from the layer sizes: value
    forward at s and s', policy forward at s (sampling), both backward passes, Adam; tanh (or ELU)
    ~45 FLOPs (its two polynomials); bytes: parameters read by 3 forwards and 2 backwards, gradient
    written and read, Adam's m and v read and written, parameters written (float32)."""
    critic_hidden = hidden if critic_hidden is None else critic_hidden
    policy, value = [obs, *hidden, head], [obs, *critic_hidden, 1]
    macs = lambda sizes: sum(a * b for a, b in zip(sizes[:-1], sizes[1:]))  # noqa: E731
    params = sum(a * b + b for sizes in (policy, value) for a, b in zip(sizes[:-1], sizes[1:]))
    tanh_units = sum(hidden) + 2 * sum(critic_hidden)
    forward = 2 * (2 * macs(value) + macs(policy)) + 3 * tanh_units * 45
    backward = sum(macs(s) + 2 * (macs(s) - s[0] * s[1]) for s in (policy, value))
    adam = 12 * params
    bytes_ = 4 * params * (5 + 2 + 4 + 1)
    return float(forward + backward + adam), float(bytes_)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps, for a smoke check")
    args = parser.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''} python {platform.python_version()} "
          f"numpy {np.__version__}")
    rows = (bench_tabular(args.quick) + bench_neural(args.quick) + bench_authors_width(args.quick)
            + bench_diagnostics(args.quick) + bench_sb3_vec(args.quick))
    width = max(len(r[0]) for r in rows)
    print(f"{'trainer':<{width}}  {'env steps/s':>12}  ratio vs baseline")
    for name, sps, baseline, ratio in rows:
        print(f"{name:<{width}}  {sps:>12,.0f}  {ratio:>6.1f}x  ({baseline})" if baseline != "-"
              else f"{name:<{width}}  {sps:>12,.0f}       1.0x  (baseline)")
    flops, bytes_ = work_per_agent_step()
    peak = peak_gflops()
    fused40 = next((sps for name, sps, base, _ in rows if name == "mountain car, fused N=40"), None)
    print(f"\nfused mountain-car agent-step: ~{flops / 1e3:.0f} kFLOP, ~{bytes_ / 1e3:.0f} KB touched (counted from "
          f"the layer sizes); one core's float32 GEMM peak here: {peak:.0f} GFLOP/s")
    if fused40 is not None:
        rate = fused40 * flops / 1e9
        print(f"at N=40: {rate:.1f} GFLOP/s on 2 cores = {rate / (2 * peak):.1%} of 2 x that peak, "
              f"{fused40 * bytes_ / 1e9:.1f} GB/s through the caches")
    flops, bytes_ = work_per_agent_step((40, 40), critic_hidden=(400, 400))
    bandwidth = memory_bandwidth()
    print(f"authors' nets agent-step: ~{flops / 1e6:.2f} MFLOP, ~{bytes_ / 1e6:.1f} MB touched; this machine's "
          f"memory bandwidth (a 256 MB copy): {bandwidth:.1f} GB/s, so at most ~{bandwidth * 1e9 / bytes_:,.0f} "
          "agent-steps/s once a batch's weights and Adam state (N x 1.97 MB) no longer fit in cache")
    for name, sps, base, _ in rows:
        if name.startswith("mountain car, authors' nets, fused"):
            print(f"  {name}: {sps * bytes_ / 1e9:.1f} GB/s moved")


if __name__ == "__main__":
    main()
