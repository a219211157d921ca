"""Environments: the env registry (``registry.py``), one module per env, and their helpers.

The gymnasium id ``pba_bench/PuddleJump-v0`` is registered by ``import pba_bench`` itself.
"""
