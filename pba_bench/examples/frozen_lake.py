"""An example potential for gymnasium's ``FrozenLake-v1`` (observation: the cell, row * size + column)."""


def closer_to_goal(obs, info, *, size: int = 4) -> float:
    """PBRS: minus the L1 distance to the goal (bottom-right), in units of the largest one (0 at the goal)."""
    row, col = divmod(int(obs), size)
    return -((size - 1 - row) + (size - 1 - col)) / (2 * (size - 1))
