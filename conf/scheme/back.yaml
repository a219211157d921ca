# Look-back PBA: F = phi(s,a) - phi(s_-1,a_-1)/gamma; no add-back (Prop. 3).
defaults:
  - scheme_schema
  - _self_

name: back
potential: pba_bench.paper_potentials:${env.name}_pba     # (obs, action, info) -> float
potential_kwargs: {}   # keyword arguments of the potential, e.g. +scheme.potential_kwargs.u1=0.2
