"""pba-bench: potential-based reward shaping and advice for stochastic policy learning.

Importing the package loads nothing heavy; ``pba_bench.envs`` registers the gymnasium envs.
"""

__version__ = "0.2.0"
