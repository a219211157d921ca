# Look-back PBA: F = phi(s,a) - phi(s_-1,a_-1)/gamma; no add-back (Prop. 3).
defaults:
  - scheme_schema
  - _self_

name: back
