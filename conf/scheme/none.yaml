# No shaping: plain advantage actor-critic (A2C).
defaults:
  - scheme_schema
  - _self_

name: none
