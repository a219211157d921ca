# Look-ahead PBA: F = gamma*phi(s',a') - phi(s,a); the actor adds phi(s,a) back.
defaults:
  - scheme_schema
  - _self_

name: ahead
