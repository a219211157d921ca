# Look-back PBA: F = phi(s,a) - phi(s_-1,a_-1)/gamma; no add-back (Prop. 3).
defaults:
  - scheme_schema
  - _self_

name: back
potential: ${scheme.action_potential}   # (obs, action, info) -> float; default: the paper's
potential_kwargs: {}   # keyword arguments of the potential, e.g. +scheme.potential_kwargs.u1=0.2
