"""Potentials for gymnasium's ``CartPole-v1`` (obs: cart position, velocity, pole angle, angular
velocity; actions 0 push left, 1 push right; +1 per step; solved at a mean return of 475)."""

from pba_bench.examples.cartpole import push_under_the_lean, upright  # noqa: F401  (the suite's defaults)

__all__ = ["upright", "push_under_the_lean"]
