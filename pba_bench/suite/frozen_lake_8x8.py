"""A potential for gymnasium's ``FrozenLake-v1`` with ``map_name=8x8``, slippery (obs: the cell,
row * 8 + column; the goal is the bottom-right cell; reward 1 there, else 0)."""

from pba_bench.examples.frozen_lake import closer_to_goal


def closer_to_goal_8x8(obs, info) -> float:
    """PBRS: minus the L1 distance to the goal in units of the largest one (0 at the goal, -1 at the
    start). It ignores the holes, so it can lead toward one: advice, not the answer."""
    return closer_to_goal(obs, info, size=8)


def toward_goal(obs, action, info) -> float:
    """PBA: 1 for an action toward the goal (down 1 or right 2 of left 0, down 1, right 2, up 3), else
    0; 0 at the goal itself. On the slippery lake the intended move happens only 1/3 of the time,
    and it ignores the holes: advice again."""
    return 0.0 if int(obs) == 63 else float(int(action) in (1, 2))


def toward_goal_advice(obs, action, next_obs) -> float:
    """The advice reward R'(obs, action, next_obs) of ``scheme=dpba`` / ``pies``: ``toward_goal``'s value
    for the action chosen, whatever the slippery lake made of it (the advice is about the choice, so
    ``next_obs`` is not read; ``toward_goal`` reads no ``info``)."""
    return toward_goal(obs, action, {})
