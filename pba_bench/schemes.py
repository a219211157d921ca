"""The shaping schemes as specs: every ``scheme=<name>`` choice and what it needs, like ``EnvSpec`` and ``AlgoSpec``.

A ``SchemeSpec`` says what a scheme needs (no potential, a state potential Phi(s), an action
potential phi(s, a), or an advice reward R'(s, a, s') it learns a potential from), whether it
learns its potential while training, who applies it (nobody; a reward wrapper any learner can
sit under; or the learner itself, which must cooperate), the wrapper where one can express it,
and the form of ``shaping.shaped_td`` its F takes in the compiled loops (``td_form``). Every list
of scheme names and every branch on a name elsewhere derives from ``SCHEMES``; the tests are
parametrised over it (``tests/test_schemes.py``). A new scheme is one entry here plus its rule.

Imports nothing of the package but ``errors``: any layer may read it.
"""

from __future__ import annotations

from dataclasses import dataclass

from pba_bench.errors import ConfigError

POTENTIALS = ("none", "state", "action", "advice")  # what a scheme needs from the config
APPLIERS = ("nobody", "wrapper", "learner")  # who turns it into a learning signal
# The forms of F that ``shaping.shaped_td`` computes, in its codes' order (paper Sec. III-C):
# none F = 0; pbrs F = gamma Phi(s') - Phi(s); ahead F = gamma phi(s',a') - phi(s,a) (eq. 1);
# back F = phi(s,a) - phi(s_-1,a_-1)/gamma (eq. 2).
TD_FORMS = ("none", "pbrs", "ahead", "back")


@dataclass(frozen=True)
class SchemeSpec:
    """One scheme. ``potential``: what it needs (``POTENTIALS``); ``learned``: it learns its
    potential from the advice reward while training (DPBA, PIES); ``applied_by``: ``nobody`` (no
    shaping), ``wrapper`` (a reward wrapper shapes any learner's env, ``wrapper`` its class as
    ``module:Class``) or ``learner`` (the learner must cooperate: its F needs the next action or a
    learned potential); ``td_form``: the ``shaping.shaped_td`` form (``TD_FORMS``) of its F in the
    compiled loops; ``summary``: one line for docs and errors."""

    name: str
    potential: str
    applied_by: str
    td_form: str
    summary: str
    learned: bool = False
    wrapper: str | None = None

    @property
    def td_code(self) -> int:
        """The integer ``shaping.shaped_td`` takes for ``td_form``."""
        return TD_FORMS.index(self.td_form)

    @property
    def shapes(self) -> bool:
        """It changes the learning signal at all (every scheme but the baseline)."""
        return self.applied_by != "nobody"


SCHEMES: dict[str, SchemeSpec] = {s.name: s for s in (
    SchemeSpec("none", "none", "nobody", "none", "no shaping"),
    SchemeSpec("pbrs", "state", "wrapper", "pbrs", "potential-based reward shaping, F = gamma Phi(s') - Phi(s) (Ng et al. 1999)",
               wrapper="pba_bench.wrappers:PotentialShaping"),
    SchemeSpec("ahead", "action", "learner", "ahead",
               "look-ahead advice, F = gamma phi(s',a') - phi(s,a), with the actor's add-back or biased action selection"),
    SchemeSpec("back", "action", "wrapper", "back", "look-back advice, F = phi(s,a) - phi(s_-1,a_-1)/gamma",
               wrapper="pba_bench.wrappers:LookBackAdvice"),
    SchemeSpec("dpba", "advice", "learner", "ahead",
               "a potential learned from an advice reward, F = gamma Phi_{t+1}(s',a') - Phi_t(s,a) (Harutyunyan et al. 2015)",
               learned=True),
    SchemeSpec("pies", "advice", "learner", "none",
               "a learned potential acted on with a decaying weight, Q - xi_k Phi (Behboudian et al. 2022)", learned=True),
)}
NAMES = tuple(SCHEMES)
BASELINE = "none"  # what every comparison is made against
FIXED = tuple(n for n, s in SCHEMES.items() if not s.learned)  # a given potential, or none
LEARNED = tuple(n for n, s in SCHEMES.items() if s.learned)
WRAPPABLE = tuple(n for n, s in SCHEMES.items() if s.applied_by != "learner")  # a learner that only sees rewards runs them


def spec(name: str) -> SchemeSpec:
    """The spec of ``scheme=<name>``; ``ConfigError`` naming the allowed names otherwise."""
    try:
        return SCHEMES[name]
    except KeyError:
        raise ConfigError(f"scheme={name} is not allowed: one of {', '.join(NAMES)}") from None


def by_learner(name: str) -> bool:
    """Whether the learner itself must apply ``scheme=<name>`` (no reward wrapper can: look-ahead's F
    needs the next action, DPBA's and PIES's a potential learned beside Q)."""
    return spec(name).applied_by == "learner"


def needing(potential: str) -> tuple[str, ...]:
    """The schemes that need a potential of this kind (``POTENTIALS``), in ``NAMES`` order."""
    return tuple(n for n, s in SCHEMES.items() if s.potential == potential)
