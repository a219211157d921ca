"""The paper's propositions checked exactly, their measured gaps written to ``outputs/theory/``.

    python scripts/theory.py [--out outputs/theory]     # ~1 min: one JSON per proposition and check
    # Wiewiora's equivalences, one run per learner and exploration (summary.json: the measured gaps):
    pba-bench experiment=wiewiora_equivalence env.alias=false seed=5 algo=LEARNER algo.exploration=EXPLORATION \
        hydra.run.dir=outputs/theory/wiewiora_LEARNER_EXPLORATION

The setups are those of ``tests/test_exact.py`` (which asserts the same quantities under tolerances);
here the gaps themselves are recorded, so the README cites measured numbers, not tolerances.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from pba_bench import exact
from pba_bench.envs import puddle_jump as pj

ROOT = Path(__file__).resolve().parents[1]


def _policy(rng, scale=0.5):
    return exact.softmax(rng.normal(size=(100, 5)) * scale)


def _potential(rng, shape):
    phi = rng.normal(size=shape)
    phi[pj.GOAL_STATE] = 0.0
    return phi


def prop1(out: Path) -> None:
    """Prop. 1: J_shaped = J - phi(s0) for any policy; the best memoryless policy is unchanged."""
    rng = np.random.default_rng(1)
    gaps = []
    for alias in (True, False):
        for gamma in (1.0, 0.9):
            model = pj.exact_model(0.3, alias)
            phi = _potential(rng, 100)
            for _ in range(5):
                pi = _policy(rng)
                plain = exact.evaluate(model, pi, gamma).J
                shaped = exact.evaluate(model, pi, gamma, reward=exact.pbrs_reward(model, phi, gamma)).J
                gaps.append(abs(shaped - (plain - phi[model.start])))
    model = pj.exact_model(0.2, alias=True)
    phi = _potential(np.random.default_rng(2), 100)
    plain = exact.best_memoryless_policy(model)
    shaped = exact.best_memoryless_policy(replace(model, R=exact.pbrs_reward(model, phi, 1.0)))
    exact.write_gap(out, "prop1_pbrs_shift", "J_shaped - (J - phi(s0)) = 0 for every policy", max(gaps),
                    policies=20, p_jump=0.3, alias=[True, False], gamma=[1.0, 0.9], rng_seed=1)
    exact.write_gap(out, "prop1_optimum", "PBRS leaves the best memoryless policy unchanged",
                    float(np.abs(plain.pi - shaped.pi).max()), p_jump=0.2, alias=True, rng_seed=2,
                    j_star_gap=abs(shaped.evaluation.J - (plain.evaluation.J - phi[model.start])))


def gradients(out: Path) -> None:
    """Thm. 1 (each scheme's mean actor step vs a finite-difference grad J_M), Prop. 3, look-back's gap."""
    model = pj.exact_model(0.5, alias=False)
    theta = np.random.default_rng(0).normal(size=(100, 5)) * 0.5
    phi_s, phi_sa = pj.paper_potential_tables()
    grad = exact.finite_difference_gradient(model, theta, 1.0)
    scale = float(np.abs(grad).max())
    setup = {"p_jump": 0.5, "alias": False, "gamma": 1.0, "theta": "normal(0, 0.5), rng_seed 0",
             "potentials": "the paper's", "grad": "central differences, eps 1e-5"}
    for scheme, add_back, name in [("none", False, "thm1_none"), ("pbrs", False, "thm1_pbrs"),
                                   ("ahead", True, "thm1_lookahead"), ("ahead", False, "thm1_lookahead_no_add_back"),
                                   ("back", False, "thm1_lookback")]:
        update = exact.expected_actor_update(model, theta, scheme, phi_s, phi_sa, 1.0, add_back)
        claim = f"the mean {scheme} actor step{' with the add-back' if add_back else ''} equals grad J_M"
        exact.write_gap(out, name, claim, float(np.abs(update - grad).max()), scale, **setup)
    with_ab = exact.expected_actor_update(model, theta, "back", phi_s, phi_sa, 1.0, add_back=True)
    without = exact.expected_actor_update(model, theta, "back", phi_s, phi_sa, 1.0, add_back=False)
    exact.write_gap(out, "prop3_lookback_add_back", "the add-back does not change look-back's mean actor step",
                    float(np.abs(with_ab - without).max()), scale, **setup)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "outputs/theory")
    out = parser.parse_args().out
    prop1(out)
    gradients(out)
    for path in sorted(out.glob("*.json")):
        print(path)


if __name__ == "__main__":
    main()
