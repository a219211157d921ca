# @package _global_
# The paper's text where it speaks, this repo's documented choices where it is silent: the
# defaults of every group, so this setting changes nothing. See docs/configuration.md#settings.
setting: paper_text
