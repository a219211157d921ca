"""Wiewiora's equivalences as an experiment (``experiment=wiewiora_equivalence``), like Prop. 2's for soft-Q.

(a) PBRS with potential Phi(s) from Q0 learns exactly like no shaping from Q0 + Phi(s) (Wiewiora,
JAIR 2003); (b) look-ahead advice with biased action selection (acting on Q + phi) learns exactly
like no advice from Q0 + phi(s, a) (Wiewiora et al., ICML 2003). "Exactly": on the same seed (the
same random stream) both agents take the same actions, and Q' = Q + Phi after every update. Both
hold for Q-learning, SARSA and Expected SARSA (whose look-ahead F takes phi(s', .)'s expectation under
the behaviour policy, docs/theory.md), epsilon-greedy and Boltzmann, with Phi(terminal) = 0. A potential
that changes while learning (DPBA's, corrected) breaks (b) at the first update that changes it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pba_bench import potentials
from pba_bench.trainers import run as run_
from pba_bench.trainers import td_control
from pba_bench.trainers.traces import compare

PAIRS = {"pbrs": "potential", "ahead": "action_potential"}  # shaped scheme -> the q_init that matches it


def pair(run: run_.Run, scheme_name: str) -> tuple:
    """(shaped run, plain run) of equivalence ``scheme_name`` ("pbrs" or "ahead") for a ``Run`` of
    q_learning, sarsa or expected_sarsa: the shaped one from Q0 = 0 with the scheme's potential, the plain one
    (scheme none) from Q0 + that potential."""
    kind = potentials.kind_of(scheme_name)
    potential = run.scheme.init_potential(kind)
    shaped = replace(run, scheme=replace(run.scheme, name=scheme_name, potential=potential),
                     algo=replace(run.algo, q_init="zero"))
    plain = replace(run, scheme=replace(run.scheme, name="none", potential=None),
                    algo=replace(run.algo, q_init=PAIRS[scheme_name]))
    return shaped, plain


def equivalence(run: run_.Run) -> dict:
    """(a) and (b) on a ``Run``'s env, learner, exploration and seed: per pair, ``traces.compare``'s fields
    and the largest |Q' - Q - Phi| at the end."""
    out = {}
    for scheme_name, q_init in PAIRS.items():
        shaped_run, plain_run = pair(run, scheme_name)
        shaped = td_control.train_run(shaped_run, record=True)
        plain = td_control.train_run(plain_run, record=True)
        init = plain.params["Q"] - shaped.params["Q"]
        model = run.env_spec.tabular_model(run.env)
        table, _ = td_control.observation_tables(run.env, run.scheme, q_init, model)
        out[scheme_name] = {**compare(shaped, plain), "max_abs_q_gap_final": float(np.abs(init - table).max()),
                            "terminal_transitions": int(shaped.curve["reached_goal"].sum())}
    return out


def of(env, algo, seed: int, episodes: int) -> dict:
    """``equivalence`` of a ``Run`` made from objects (the env's built-in potentials)."""
    return equivalence(run_.of(env, "none", algo, seed, episodes))


def summary(run: run_.Run) -> dict:
    """``experiment=wiewiora_equivalence`` on a built ``Run``: its learner and exploration, then ``equivalence``."""
    return {"algo": run.algo.name, "exploration": run.algo.exploration, **equivalence(run)}
