"""Trainers: plain functions ``train(env, scheme, algo, seed, episodes) -> RunResult``."""
