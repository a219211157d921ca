# PBRS: F = gamma*phi(s') - phi(s).
defaults:
  - scheme_schema
  - _self_

name: pbrs
