"""How a cluster job that ended without a result is named (pba_bench.sweeper), from submitit's texts."""

from pba_bench import sweeper


class UncompletedJobError(Exception):
    pass


def _failed(stream: str) -> UncompletedJobError:
    return UncompletedJobError(f"Job 7 (task: 0) with path /x\nhas not produced any output (state: FAILED)\n"
                               f"Error stream produced:\n----------------------------------------\n{stream}")


def test_a_failed_state_is_named_by_what_the_jobs_own_log_says():
    timed_out = _failed("submitit WARNING (2026-12-18) - Caught signal SIGUSR2 on node: this job is timed-out.\n")
    assert "it reached its time limit (hydra.launcher.timeout_min) (Slurm state FAILED)" in \
        sweeper.ended_without_result(timed_out)
    memory = _failed("slurmstepd: error: Detected 1 oom_kill event: exceeded memory limit\n")
    assert "it ran out of memory (hydra.launcher.mem_gb) (Slurm state FAILED)" in sweeper.ended_without_result(memory)
    other = sweeper.ended_without_result(_failed("Traceback (most recent call last):\n"))
    assert other.startswith("a cluster job ended without a result: Slurm state FAILED;")
