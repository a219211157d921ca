"""The policy map of a tabular run on a grid env: the greedy action and the value of every cell."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors, patches  # noqa: E402

from pba_bench.envs.spec import GridLayout  # noqa: E402


def draw(grid: GridLayout, actions: np.ndarray, values: np.ndarray, title: str) -> bytes:
    """PNG bytes: each cell coloured by the value of the observation seen there, an arrow for its
    greedy action (a letter for an action without a direction), the grid's marks (puddle blue,
    S and G, the aliased cells outlined). ``actions`` and ``values`` are per observation index."""
    cells = grid.obs_of_cell
    height, width = cells.shape
    shown = np.where(cells >= 0, values[np.maximum(cells, 0)], np.nan)
    fig, ax = plt.subplots(figsize=(1 + 0.55 * width, 0.5 + 0.55 * height), dpi=100)
    # symmetric-log colours: values near the goal are hundreds of times those near the start
    image = ax.imshow(shown, origin="lower", cmap="viridis", extent=(-0.5, width - 0.5, -0.5, height - 0.5),
                      norm=colors.SymLogNorm(linthresh=1.0, vmin=np.nanmin(shown), vmax=np.nanmax(shown)))
    fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04, label="value (symmetric log scale)")
    for (x, y) in grid.marks.get("puddle", ()):
        ax.add_patch(patches.Rectangle((x - 0.5, y - 0.5), 1, 1, facecolor="#6ea0dc", hatch="//", edgecolor="white",
                                       lw=0))
    for (x, y) in grid.marks.get("aliased", ()):
        ax.add_patch(patches.Rectangle((x - 0.45, y - 0.45), 0.9, 0.9, fill=False, edgecolor="orange", lw=2.5))
    for name, letter in (("start", "S"), ("goal", "G")):
        for (x, y) in grid.marks.get(name, ()):
            ax.text(x - 0.32, y + 0.18, letter, color="white", fontsize=8, fontweight="bold")
    goals = set(grid.marks.get("goal", ()))
    for y in range(height):
        for x in range(width):
            if cells[y, x] < 0 or (x, y) in goals:
                continue
            a = int(actions[cells[y, x]])
            move = grid.moves[a]
            if move is None:
                ax.text(x, y, grid.action_names[a][0].upper(), ha="center", va="center", color="red",
                        fontsize=9, fontweight="bold")
            else:
                dx, dy = move
                ax.annotate("", xy=(x + 0.35 * dx, y + 0.35 * dy), xytext=(x - 0.3 * dx, y - 0.3 * dy),
                            arrowprops=dict(arrowstyle="->", color="white", lw=1.5))
    ax.set_xticks(range(width))
    ax.set_yticks(range(height))
    ax.set_title(title, fontsize=9)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()
