# Look-ahead PBA: F = gamma*phi(s',a') - phi(s,a); the actor adds phi(s,a) back.
defaults:
  - scheme_schema
  - _self_

name: ahead
potential: pba_bench.paper_potentials:${env.name}_pba    # (obs, action, info) -> float
potential_kwargs: {}   # keyword arguments of the potential, e.g. +scheme.potential_kwargs.u1=0.2
