# Look-ahead PBA: F = gamma*phi(s',a') - phi(s,a); the actor adds phi(s,a) back.
defaults:
  - scheme_schema
  - _self_

name: ahead
potential: ${scheme.action_potential}   # (obs, action, info) -> float; default: the paper's
potential_kwargs: {}   # keyword arguments of the potential, e.g. +scheme.potential_kwargs.u1=0.2
