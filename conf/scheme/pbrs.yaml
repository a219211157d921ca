# PBRS: F = gamma*phi(s') - phi(s).
defaults:
  - scheme_schema
  - _self_

name: pbrs
potential: ${scheme.state_potential}   # (obs, info) -> float; default: the paper's, see docs/potentials.md
potential_kwargs: {}   # keyword arguments of the potential, e.g. +scheme.potential_kwargs.u1=0.2
