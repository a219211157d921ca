"""pba-bench: potential-based reward shaping and advice for stochastic policy learning."""

from pba_bench import envs  # noqa: F401  (registers the gymnasium envs)

__version__ = "0.1.0"
