"""Every error pba-bench raises on purpose, under one base: the CLI catches ``PbaBenchError`` once
and prints its message as one line. A leaf module: it imports nothing of ours."""


class PbaBenchError(Exception):
    """Base of the errors whose message is meant for the user, as one line."""


class ConfigError(PbaBenchError, ValueError):
    """A config value is out of range or incompatible; the message names the key, value and what is allowed."""


class PotentialError(PbaBenchError, ValueError):
    """A potential returned something other than one finite number, or raised."""


class SweepMismatchError(PbaBenchError, ValueError):
    """A stored complete run was made with a different config or numerics version than the sweep asks for."""


class BatchMismatchError(PbaBenchError, ValueError):
    """Runs trained together in one batch disagree on something the batch shares (the key is named)."""


class SingularPolicyError(PbaBenchError, ValueError):
    """An exact policy evaluation has no solution (the policy never reaches the goal from a state it visits)."""


class NoRunsError(PbaBenchError, ValueError):
    """A report found no complete training runs to report."""


class DamagedRunError(PbaBenchError, ValueError):
    """A run folder's record is damaged: the message names the file and what is wrong with it."""


class SummaryMismatchError(DamagedRunError):
    """A run's summary says other than its curve gives: one of them was edited, neither is trusted."""


class JobFailedError(PbaBenchError):
    """Jobs of a sweep failed or were killed; the runs of the other jobs are kept."""


class LearnerError(PbaBenchError):
    """A user's learner (``algo=external``) broke its contract: the message names what it returned."""


class EvalError(PbaBenchError):
    """A run ``pba-bench-eval`` cannot play: no saved policy, not a training run, not a grid for a policy map."""


class SweepBusyError(PbaBenchError):
    """Another live sweep holds the sweep folder's lease (``pba_bench.lease``): the message names it."""


class LeaseLostError(PbaBenchError):
    """A job's sweep no longer holds its folder's lease (it died, was interrupted or was taken over)."""


class ReportError(PbaBenchError):
    """A sweep's runs finished but its report could not be written (the message says why)."""
